//! The waypoint CSV reader on arbitrary bytes; a path that reads is sampled along its time span.
#![no_main]

use fractrack_control::trajectory::{Trajectory, Waypoints};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(path) = Waypoints::from_csv(text) {
            let t = path.times();
            let (t0, t1) = (t[0], t[t.len() - 1]);
            for k in 0..=16 {
                let _ = path.sample(t0 + (t1 - t0) * k as f64 / 16.0);
            }
        }
    }
});
