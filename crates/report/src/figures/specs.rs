//! The figures of one trajectory, described as [`FigureSpec`]s, and the order they are drawn
//! in. What they share (the runs, the reference, each controller's look, the legend) is in
//! `trajectory.rs`; each kind of figure is described in its own file.

use super::spec::FigureSpec;
use super::trajectory::Trajectory;
use super::{FigureOptions, gains, path, position, torque, tracking_error};
use crate::model::Comparison;

/// The figures of `trajectory` in drawing order: path, x, y, error, torque, and the gains
/// when a run has scheduled gains.
pub(super) fn figure_specs<'a>(
    c: &'a Comparison,
    trajectory: &'a str,
    opts: &'a FigureOptions,
) -> Vec<FigureSpec> {
    let Some(t) = Trajectory::of(c, trajectory, opts) else {
        return Vec::new();
    };
    let mut specs = vec![path::figure(&t)];
    specs.extend(position::figures(&t));
    specs.push(tracking_error::figure(&t));
    specs.push(torque::figure(&t));
    specs.extend(gains::figure(&t));
    specs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::FigureKind;
    use crate::model::{RunData, Series};
    use fractrack_results::signal as sig;

    #[test]
    fn torque_spikes_get_a_zoomed_panel_and_notes() {
        let t: Vec<f64> = (0..=200).map(|k| f64::from(k) * 0.05).collect();
        let mut tau: Vec<f64> = t.iter().map(|t| 0.5 * t.sin()).collect();
        tau[0] = 350.0;
        tau[60] = -2133.0;
        let series = Series::default()
            .with(sig::X_D, t.clone())
            .with(sig::Y_D, t.clone())
            .with(sig::X, t.clone())
            .with(sig::Y, t.clone())
            .with(sig::TAU_R, tau.clone())
            .with(sig::TAU_L, vec![0.2; t.len()])
            .with(sig::T, t.clone());
        let run = |c: &str| RunData {
            trajectory: "l-shape".into(),
            controller: c.into(),
            series: series.clone(),
            metrics: crate::Metrics::UNAVAILABLE,
            incomplete: None,
        };
        let c = Comparison {
            setup: crate::Setup::new("t"),
            runs: vec![run("pid"), run("fopid")],
        };
        let opts = FigureOptions {
            torque_reference: Some(3.0),
            ..Default::default()
        };
        let specs = figure_specs(&c, "l-shape", &opts);
        let kinds: Vec<FigureKind> = specs.iter().map(|s| s.kind).collect();
        // every kind but the gains: no run has scheduled gains
        assert_eq!(kinds, FigureKind::ALL[..5]);
        let torque = &specs[4];
        // τ_r whole, τ_r at ±6 N·m, τ_l whole (no spike: no zoom)
        assert_eq!(torque.panels.len(), 3);
        assert_eq!(torque.panels[1].y_range, Some((-6.0, 6.0)));
        assert_eq!(
            torque.panels[0].notes,
            [
                "spikes beyond ±6 N·m (largest two):",
                "PID: 350 N·m at 0.00 s, -2133 N·m at 3.00 s",
                "FOPID: 350 N·m at 0.00 s, -2133 N·m at 3.00 s",
            ]
        );
        assert_eq!(torque.panels[0].marks.len(), 4);
        // identical runs: the legend says so
        assert!(
            torque.legend_notes.iter().any(|n| n == "τ_r: PID = FOPID"),
            "{:?}",
            torque.legend_notes
        );
        assert!(specs[0].legend_notes.iter().any(|n| n == "PID = FOPID"));
    }
}
