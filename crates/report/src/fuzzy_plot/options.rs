//! The size and resolution of the fuzzy figures, and the units on their axes.

use crate::ReportError;

/// Size and resolution of the fuzzy figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyPlotOptions {
    /// figure width, px
    pub width: u32,
    /// figure height, px
    pub height: u32,
    /// grid points per input axis of a surface (≥ 3)
    pub grid: usize,
    /// about this many contour levels (≥ 2)
    pub levels: usize,
    /// samples per term over a variable's range (≥ 16), besides the terms' breakpoints
    pub mf_samples: usize,
    /// also write PNG files (SVG is always produced)
    pub png: bool,
    /// `(variable, unit)` pairs; a variable not listed takes the unit its description ends
    /// with (`…, m/s`), if any
    pub units: Vec<(String, String)>,
}

impl Default for FuzzyPlotOptions {
    fn default() -> Self {
        Self {
            width: 760,
            height: 560,
            grid: 81,
            levels: 10,
            mf_samples: 401,
            png: true,
            units: Vec::new(),
        }
    }
}

impl FuzzyPlotOptions {
    pub(super) fn validate(&self) -> Result<(), ReportError> {
        let bad = |option, value: String, reason| {
            Err(ReportError::InvalidOption {
                option,
                value,
                reason,
            })
        };
        if !(400..=8000).contains(&self.width) {
            return bad("width", self.width.to_string(), "must be 400 to 8000 px");
        }
        if !(300..=8000).contains(&self.height) {
            return bad("height", self.height.to_string(), "must be 300 to 8000 px");
        }
        if !(3..=1001).contains(&self.grid) {
            return bad("grid", self.grid.to_string(), "must be 3 to 1001 points");
        }
        if !(2..=50).contains(&self.levels) {
            return bad("levels", self.levels.to_string(), "must be 2 to 50");
        }
        if !(16..=100_000).contains(&self.mf_samples) {
            return bad(
                "mf_samples",
                self.mf_samples.to_string(),
                "must be 16 to 100000",
            );
        }
        Ok(())
    }

    /// The unit of a variable: from [`Self::units`], else the `, UNIT` its description ends
    /// with (a word of 1 to 12 characters without spaces), else `None`.
    pub fn unit_of(&self, name: &str, description: &str) -> Option<String> {
        if let Some((_, u)) = self.units.iter().find(|(n, _)| n == name) {
            return Some(u.clone());
        }
        let (_, tail) = description.rsplit_once(", ")?;
        let tail = tail.trim();
        (!tail.is_empty() && tail.chars().count() <= 12 && !tail.contains(char::is_whitespace))
            .then(|| tail.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_from_options_or_description() {
        let o = FuzzyPlotOptions {
            units: vec![("k_p".into(), "N·m/(m/s)".into())],
            ..Default::default()
        };
        assert_eq!(o.unit_of("k_p", "gain").as_deref(), Some("N·m/(m/s)"));
        assert_eq!(
            o.unit_of("e_v", "velocity error e_v = v_ref - v, m/s")
                .as_deref(),
            Some("m/s")
        );
        assert_eq!(o.unit_of("k_i", "integral gain K_I"), None);
        assert_eq!(o.unit_of("x", "a, b c"), None);
    }
}
