//! Size and resolution of the figures.

use crate::ReportError;

/// Size and resolution of the figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOptions {
    /// figure width, px (SVG user units and PNG pixels)
    pub width: u32,
    /// height of one panel, px (a figure with k panels is about k times as high)
    pub panel_height: u32,
    /// at most this many points per drawn line (≥ 16)
    pub max_points: usize,
    /// also write PNG files (SVG is always produced)
    pub png: bool,
    /// draw ±this torque, N·m, as dashed lines in the torque figure (an actuator's
    /// capability); [`crate::write_report_with`] fills it from the actuator reference
    pub torque_reference: Option<f64>,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            width: 900,
            panel_height: 320,
            max_points: 2000,
            png: true,
            torque_reference: None,
        }
    }
}

impl FigureOptions {
    pub(crate) fn validate(&self) -> Result<(), ReportError> {
        if !(400..=8000).contains(&self.width) {
            return Err(ReportError::InvalidOption {
                option: "width",
                value: self.width.to_string(),
                reason: "must be 400 to 8000 px",
            });
        }
        if let Some(t) = self.torque_reference
            && !(t.is_finite() && t > 0.0)
        {
            return Err(ReportError::InvalidOption {
                option: "torque_reference",
                value: t.to_string(),
                reason: "must be a positive torque in N·m",
            });
        }
        if !(120..=8000).contains(&self.panel_height) {
            return Err(ReportError::InvalidOption {
                option: "panel_height",
                value: self.panel_height.to_string(),
                reason: "must be 120 to 8000 px",
            });
        }
        if self.max_points < 16 {
            return Err(ReportError::InvalidOption {
                option: "max_points",
                value: self.max_points.to_string(),
                reason: "must be at least 16",
            });
        }
        Ok(())
    }
}
