//! Which figures a trajectory has, and their numbers in the paper.

/// Which of a trajectory's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FigureKind {
    /// path in the plane
    Path,
    /// x(t) and e_X
    X,
    /// y(t) and e_Y
    Y,
    /// the tracking error e(t) on a log axis
    Error,
    /// wheel torques τ_r(t), τ_l(t)
    Torque,
    /// scheduled gains of the fuzzy controllers
    Gains,
}

impl FigureKind {
    /// Every kind, in the order the figures of a trajectory are drawn.
    pub const ALL: [FigureKind; 6] = [
        Self::Path,
        Self::X,
        Self::Y,
        Self::Error,
        Self::Torque,
        Self::Gains,
    ];

    /// The file-name suffix: `path`, `x`, `y`, `error`, `torque`, `gains`.
    pub fn suffix(self) -> &'static str {
        match self {
            Self::Path => "path",
            Self::X => "x",
            Self::Y => "y",
            Self::Error => "error",
            Self::Torque => "torque",
            Self::Gains => "gains",
        }
    }
}

/// The paper's figure numbers (path, x, y) for the five trajectories of docs/scenarios.md.
pub fn paper_figures(trajectory: &str) -> Option<(u32, u32, u32)> {
    match trajectory {
        "line" => Some((6, 7, 8)),
        "l-shape" => Some((9, 10, 11)),
        "sinusoid" => Some((12, 13, 14)),
        "circle" => Some((15, 16, 17)),
        "lemniscate" => Some((18, 19, 20)),
        _ => None,
    }
}
