//! Evaluation allocates nothing: a counting global allocator watches `evaluate`.

mod common;

use std::alloc::{GlobalAlloc, Layout, System as SysAlloc};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use fractrack_fuzzy::*;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count only this thread's allocations while set (the test harness allocates elsewhere).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { SysAlloc.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { SysAlloc.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { SysAlloc.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn assert_no_alloc(mut s: System, inputs: &[Vec<f64>]) {
    let mut out = vec![0.0; s.output_count()];
    // warm-up, then count
    let _ = s.evaluate(&inputs[0], &mut out);
    let before = ALLOCS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    for x in inputs {
        let _ = s.evaluate(x, &mut out);
    }
    let _ = s.evaluate(&[f64::NAN; 8][..s.input_count()], &mut out);
    COUNTING.with(|c| c.set(false));
    assert_eq!(
        ALLOCS.load(Ordering::SeqCst) - before,
        0,
        "evaluate allocated"
    );
}

fn grid2() -> Vec<Vec<f64>> {
    let mut v = vec![];
    for i in 0..21 {
        for j in 0..21 {
            v.push(vec![
                -1.5 + 3.0 * i as f64 / 20.0,
                -3.0 + 6.0 * j as f64 / 20.0,
            ]);
        }
    }
    v
}

#[test]
fn evaluation_is_allocation_free() {
    // the counter works: building allocates
    let before = ALLOCS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let s = common::paper_system(Integration::Exact, 1000);
    COUNTING.with(|c| c.set(false));
    assert!(ALLOCS.load(Ordering::SeqCst) > before);
    drop(s);
    for integration in [
        Integration::Exact,
        Integration::Midpoint,
        Integration::Endpoints,
    ] {
        assert_no_alloc(common::paper_system(integration, 101), &grid2());
    }
    // curved terms, algebraic sum, Highest activation, Function terms, bisector
    let mut e = common::paper_engine(Integration::Exact, 1000);
    for v in &mut e.outputs {
        let (lo, hi) = (v.min, v.max);
        for (k, t) in v.terms.iter_mut().enumerate() {
            let c = lo + (hi - lo) * k as f64 / 4.0;
            t.kind = TermKind::Gaussian {
                mean: c,
                sd: (hi - lo) / 8.0,
            };
        }
    }
    e.outputs[1].aggregation = Some(SNorm::AlgebraicSum);
    e.outputs[2].defuzzifier = Defuzzifier::Integral {
        rule: IntegralRule::Bisector,
        resolution: 200,
        integration: Integration::Midpoint,
    };
    e.rule_blocks[0].activation = Activation::Highest { count: 3 };
    assert_no_alloc(e.build().unwrap(), &grid2());
    let mut e = Engine::new("f");
    e.inputs.push(InputVariable::new("u", 0.0, 10.0));
    e.outputs.push(
        OutputVariable::new("a", -10.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::Automatic))
            .with_term(Term::new(
                "f",
                TermKind::Function {
                    formula: Formula::parse("sin(u)/u + x^2").unwrap(),
                },
            )),
    );
    e.rule_blocks.push(RuleBlock::new("", None, None, None));
    e.add_rule(0, "if u is any then a is f").unwrap();
    assert_no_alloc(
        e.build().unwrap(),
        &(0..50).map(|i| vec![i as f64 / 5.0]).collect::<Vec<_>>(),
    );
}
