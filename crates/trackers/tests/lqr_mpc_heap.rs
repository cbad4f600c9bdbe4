//! The steps of `lqr` and `mpc` allocate nothing once built: counted with a global allocator
//! (the pattern of `crates/control/tests/builtin_heap.rs`).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fractrack_control::{CommandLimits, Pose2, Twist};
use fractrack_trackers::{
    CommandHistory, Lqr, LqrParams, Path, Tracker, TrackerContext, TrackerInput, Window,
};

struct Counting;

thread_local! {
    /// This thread's allocations: the test harness's other threads (spawning the next test,
    /// writing results) allocate meanwhile, and a process-wide counter would count them.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    /// The bytes this thread's allocations asked for.
    static BYTES: Cell<usize> = const { Cell::new(0) };
}

fn count(bytes: usize) {
    // `try_with`: no count while the thread-local is being torn down
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
    let _ = BYTES.try_with(|c| c.set(c.get() + bytes));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn bytes() -> usize {
    BYTES.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        // SAFETY: forwarded unchanged to the system allocator
        unsafe { System.alloc(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size);
        // SAFETY: forwarded unchanged to the system allocator
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn circle() -> Path {
    // a circle of radius 1 sampled every 0.05 rad
    let poses = (0..=120)
        .map(|i| {
            let a = f64::from(i) * 0.05;
            Pose2::new(a.sin(), 1.0 - a.cos(), a)
        })
        .collect();
    Path::new(poses).unwrap()
}

fn ctx() -> TrackerContext {
    TrackerContext {
        period: 0.05,
        speed: 0.5,
        limits: CommandLimits::default(),
        response: Some(fractrack_trackers::ResponsePreset::D025Tau020.params()),
        seed: 0,
    }
}

/// What the steps from the 10th on allocated.
#[derive(Debug, Default)]
struct StepAllocations {
    /// allocations in `measured` (called before each step), over all 200 steps
    in_measured: usize,
    /// allocations in the steps from the 10th on
    in_steps: usize,
    /// the most allocations in one of those steps
    most_in_one_step: usize,
    /// the bytes those allocations asked for
    bytes: usize,
}

/// Steps `tracker` over 200 periods of the ideal unicycle, counting the allocations of
/// `measured` (called before each step) and of the steps from the 10th on.
fn allocations_of_steps<T: Tracker>(
    tracker: &mut T,
    path: &Path,
    mut measured: impl FnMut(&mut T, &TrackerInput<'_>),
) -> StepAllocations {
    let mut hist = CommandHistory::with_capacity(16);
    let mut pose = Pose2::new(0.05, -0.05, 0.1);
    let mut last = Twist::default();
    let mut out = StepAllocations::default();
    for k in 0..200 {
        let t = f64::from(k) * 0.05;
        let input = TrackerInput {
            t,
            pose,
            twist: last,
            path,
            window: Window { start: 0, end: 1 },
            goal: path.last(),
            last_command: last,
            in_flight: &hist,
        };
        let before = allocations();
        measured(tracker, &input);
        let middle = allocations();
        let middle_bytes = bytes();
        let u = tracker.command(&input).unwrap();
        out.in_measured += middle - before;
        if k >= 10 {
            let n = allocations() - middle;
            out.in_steps += n;
            out.most_in_one_step = out.most_in_one_step.max(n);
            out.bytes += bytes() - middle_bytes;
        }
        hist.push(t, u);
        pose = fractrack_trackers::response::advance(pose, u.v, u.omega, 0.05);
        last = u;
    }
    out
}

#[test]
fn lqr_steps_do_not_allocate() {
    let path = circle();
    let mut lqr = Lqr::new(LqrParams::default(), &ctx()).unwrap();
    let a = allocations_of_steps(&mut lqr, &path, |_, _| {});
    assert_eq!(a.in_steps, 0);
}

/// The part of the step the project owns ([`Mpc::prepare`]: references, prediction, the QP's
/// values written in place) allocates nothing. Clarabel 0.11.1's `solve` allocates exactly one
/// block per call, its timer tree's: `Info::reset` resets the `solve` timer, whose
/// `InnerTimer::reset` clears its children; the child `IP iteration` is re-created with an
/// empty `HashMap`, which allocates its table (4 buckets of a `&str` and an `InnerTimer`,
/// 404 bytes on x86_64) when its first sub-timer is started; the previous table is freed by
/// the clear. No setting or public field turns the timers off. Pinned here at exactly one
/// block of at most 512 bytes per step, so that a change either way is noticed
/// (docs/trackers/mpc.md, "The solver").
#[cfg(feature = "mpc")]
#[test]
fn mpc_steps_allocate_only_clarabels_timer_table() {
    use fractrack_trackers::{Mpc, MpcParams};
    let path = circle();
    for delay_aware in [false, true] {
        let params = MpcParams {
            delay_aware,
            ..MpcParams::default()
        };
        let mut mpc = Mpc::new(params, &ctx()).unwrap();
        let a = allocations_of_steps(&mut mpc, &path, |m, input| {
            m.prepare(input);
        });
        println!(
            "delay_aware = {delay_aware}: {} allocations, {} bytes in 190 steps",
            a.in_steps, a.bytes
        );
        assert_eq!(a.in_measured, 0, "delay_aware = {delay_aware}");
        assert_eq!(a.in_steps, 190, "delay_aware = {delay_aware}: {a:?}");
        assert_eq!(a.most_in_one_step, 1, "delay_aware = {delay_aware}: {a:?}");
        assert!(a.bytes <= 190 * 512, "delay_aware = {delay_aware}: {a:?}");
    }
}
