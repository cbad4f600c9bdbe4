//! `lqr` and `mpc` against fixtures computed by tools nobody here wrote
//! (`tools/trackers_lqr_mpc_reference.py`: scipy's `solve_discrete_are`, and the MPC's QP
//! written in cvxpy and solved by Clarabel's Python build at 1e-10): a user solving the same
//! Riccati equation or QP elsewhere gets the same gain and the same command.

use fractrack_control::CommandLimits;
use fractrack_trackers::{Lqr, LqrParams, TrackerContext};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn ctx(period: f64, speed: f64) -> TrackerContext {
    TrackerContext {
        period,
        speed,
        limits: CommandLimits::default(),
        response: None,
        seed: 0,
    }
}

/// K to 1e-9 relative (the DARE is solved to 1e-12; scipy's residuals are ≤ 3e-15).
#[test]
fn lqr_gains_match_scipy() {
    let fixture = load("lqr_reference.json");
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 60);
    let mut worst: f64 = 0.0;
    for c in cases {
        let params = LqrParams {
            q_y: f(&c["q_y"]),
            q_phi: f(&c["q_phi"]),
            r: f(&c["r"]),
            k_s: 1.0,
        };
        let k = params.gain(f(&c["v_r"]), f(&c["period"])).unwrap();
        // the same through the tracker
        let lqr = Lqr::new(params, &ctx(f(&c["period"]), f(&c["v_r"]))).unwrap();
        assert_eq!(lqr.gain().0, k);
        for (i, ki) in k.iter().enumerate() {
            let expected = f(&c["k"][i]);
            let rel = (ki - expected).abs() / expected.abs();
            worst = worst.max(rel);
            assert!(rel <= 1e-9, "{c}: k[{i}] = {ki} vs {expected} ({rel:e})");
        }
    }
    println!("worst relative difference of K from scipy: {worst:e}");
}

#[cfg(feature = "mpc")]
mod mpc {
    use super::*;
    use fractrack_control::{Pose2, Twist};
    use fractrack_trackers::{
        CommandHistory, Mpc, MpcParams, Path, Tracker, TrackerFault, TrackerInput, Window,
    };

    fn limits(v: &Value) -> CommandLimits {
        let get = |k: &str| v.get(k).map(f);
        CommandLimits {
            v_max: get("v_max"),
            omega_max: get("omega_max"),
            a_max: get("a_max"),
            alpha_max: get("alpha_max"),
        }
    }

    fn params(v: &Value) -> MpcParams {
        let arr = |k: &str, i: usize| f(&v[k][i]);
        MpcParams {
            horizon: v["horizon"].as_u64().unwrap() as usize,
            q: [arr("q", 0), arr("q", 1), arr("q", 2)],
            r: [arr("r", 0), arr("r", 1)],
            r_d: [arr("r_d", 0), arr("r_d", 1)],
            delay_aware: false,
        }
    }

    /// u_0 to 1e-6 (both sides stop at an interior-point tolerance, 1e-8 here and 1e-10 in the
    /// fixture; observed: 3.4e-8 at most, in `short_horizon_other_weights`),
    /// the references to 1e-12.
    #[test]
    fn mpc_commands_match_cvxpy_and_clarabel() {
        let fixture = load("mpc_reference.json");
        let cases = fixture["cases"].as_array().unwrap();
        assert!(cases.len() >= 10);
        let mut worst: f64 = 0.0;
        for c in cases {
            let name = c["name"].as_str().unwrap();
            let poses: Vec<Pose2> = c["path"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| Pose2::new(f(&p[0]), f(&p[1]), f(&p[2])))
                .collect();
            let path = Path::new(poses).unwrap();
            let context = TrackerContext {
                limits: limits(&c["limits"]),
                ..ctx(f(&c["period"]), f(&c["speed"]))
            };
            let mut mpc = Mpc::new(params(&c["params"]), &context).unwrap();
            let hist = CommandHistory::with_capacity(2);
            let pose = Pose2::new(f(&c["pose"][0]), f(&c["pose"][1]), f(&c["pose"][2]));
            let last = Twist::new(f(&c["last_command"][0]), f(&c["last_command"][1]));
            let input = TrackerInput {
                t: f(&c["t"]),
                pose,
                twist: last,
                path: &path,
                window: Window { start: 0, end: 1 },
                goal: path.last(),
                last_command: last,
                in_flight: &hist,
            };
            let u = mpc
                .command(&input)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let refs = c["references"].as_array().unwrap();
            assert_eq!(refs.len(), mpc.references().len(), "{name}");
            for (k, (r, m)) in refs.iter().zip(mpc.references()).enumerate() {
                for (key, got) in [
                    ("x", m.x),
                    ("y", m.y),
                    ("phi", m.phi),
                    ("v", m.v),
                    ("omega", m.omega),
                ] {
                    let want = f(&r[key]);
                    assert!(
                        (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                        "{name}: reference {k} {key} = {got} vs {want}"
                    );
                }
            }
            let (v0, w0) = (f(&c["u0"][0]), f(&c["u0"][1]));
            let err = (u.v - v0).abs().max((u.omega - w0).abs());
            worst = worst.max(err);
            println!("{name}: ({}, {}) vs ({v0}, {w0}): {err:e}", u.v, u.omega);
            assert!(err <= 1e-6, "{name}: {u:?} vs ({v0}, {w0})");
        }
        println!("worst |u_0 − cvxpy's u_0|: {worst:e}");
    }

    /// A previous command the rate bound cannot leave in one period is infeasible: a fault
    /// naming Clarabel's status, not a panic and not a NaN.
    #[test]
    fn an_infeasible_qp_is_a_solver_fault() {
        let path = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(5.0, 0.0, 0.0)]).unwrap();
        let mut mpc = Mpc::new(MpcParams::default(), &ctx(0.05, 0.5)).unwrap();
        let hist = CommandHistory::with_capacity(2);
        let input = TrackerInput {
            t: 0.0,
            pose: Pose2::default(),
            twist: Twist::default(),
            path: &path,
            window: Window { start: 0, end: 1 },
            goal: path.last(),
            last_command: Twist::new(2.0, 0.0),
            in_flight: &hist,
        };
        match mpc.command(&input) {
            Err(TrackerFault::Solver { solver, status }) => {
                assert_eq!(solver, "Clarabel");
                assert!(status.contains("Infeasible"), "{status}");
            }
            other => panic!("{other:?}"),
        }
        // and the next, feasible period solves again
        let ok = TrackerInput {
            last_command: Twist::new(0.5, 0.0),
            ..input
        };
        assert!(mpc.command(&ok).is_ok());
    }
}
