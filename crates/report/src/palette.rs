//! The one palette of every figure and animation: colour-blind-safe colours (Okabe & Ito,
//! *Color Universal Design*, 2008), a line style and a marker per controller (so curves stay
//! distinguishable in grey-scale print and where they lie on top of each other), and a
//! sequential colour map for the fuzzy control surfaces (viridis, perceptually uniform and
//! readable with every common colour-vision deficiency).
//!
//! | controller   | colour                         | line        | marker   |
//! |--------------|--------------------------------|-------------|----------|
//! | PID          | blue `#0072B2`                 | solid       | circle   |
//! | FOPID        | orange `#E69F00`               | long dashes | square   |
//! | Fuzzy-PID    | bluish green `#009E73`         | short dashes| triangle |
//! | Fuzzy-FOPIDF | vermillion `#D55E00`           | solid, wide | diamond  |
//! | reference    | black, dashed                  |             |          |
//!
//! Other controllers take the remaining Okabe–Ito colours (sky blue, reddish purple, yellow)
//! by their position among the comparison's controllers, and cycle the line styles and markers.

use plotters::style::RGBColor;

/// Okabe–Ito blue.
pub const BLUE: RGBColor = RGBColor(0, 114, 178);
/// Okabe–Ito orange.
pub const ORANGE: RGBColor = RGBColor(230, 159, 0);
/// Okabe–Ito bluish green.
pub const GREEN: RGBColor = RGBColor(0, 158, 115);
/// Okabe–Ito vermillion.
pub const VERMILLION: RGBColor = RGBColor(213, 94, 0);
/// Okabe–Ito sky blue.
pub const SKY_BLUE: RGBColor = RGBColor(86, 180, 233);
/// Okabe–Ito reddish purple.
pub const PURPLE: RGBColor = RGBColor(204, 121, 167);
/// Okabe–Ito yellow.
pub const YELLOW: RGBColor = RGBColor(240, 228, 66);

/// The colour of the reference trajectory (drawn dashed).
pub const REFERENCE_COLOR: RGBColor = RGBColor(0, 0, 0);
/// The colour of the actuator torque lines (drawn dashed).
pub const LIMIT_COLOR: RGBColor = RGBColor(110, 110, 110);

/// How a controller's line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LineStyle {
    /// a continuous line
    Solid,
    /// dashes of `dash` px separated by `gap` px
    Dashed {
        /// dash length, px
        dash: u32,
        /// gap length, px
        gap: u32,
    },
}

impl LineStyle {
    /// The SVG `stroke-dasharray` value (`None` for a solid line).
    pub fn dasharray(self) -> Option<String> {
        match self {
            LineStyle::Solid => None,
            LineStyle::Dashed { dash, gap } => Some(format!("{dash} {gap}")),
        }
    }
}

/// A marker shape drawn at sparse points of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Marker {
    /// an open circle
    Circle,
    /// an open square
    Square,
    /// an open triangle, apex up
    Triangle,
    /// an open diamond
    Diamond,
    /// a cross ×
    Cross,
}

/// Everything that identifies a controller's curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SeriesStyle {
    /// stroke colour
    pub color: RGBColor,
    /// stroke pattern
    pub line: LineStyle,
    /// stroke width, px
    pub width: u32,
    /// marker shape
    pub marker: Marker,
}

const EXTRA_COLORS: [RGBColor; 3] = [SKY_BLUE, PURPLE, YELLOW];
const LINES: [LineStyle; 4] = [
    LineStyle::Solid,
    LineStyle::Dashed { dash: 12, gap: 6 },
    LineStyle::Dashed { dash: 4, gap: 4 },
    LineStyle::Solid,
];
const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::Cross,
];

/// The style of a controller: fixed for the paper's four (see the [module docs](self)),
/// by position `index` among the comparison's controllers for any other name.
pub fn series_style(name: &str, index: usize) -> SeriesStyle {
    let fixed = |color, slot: usize, width| SeriesStyle {
        color,
        line: LINES[slot],
        width,
        marker: MARKERS[slot],
    };
    match name {
        "pid" => fixed(BLUE, 0, 2),
        "fopid" => fixed(ORANGE, 1, 2),
        "fuzzy-pid" => fixed(GREEN, 2, 2),
        "fuzzy-fopidf" => fixed(VERMILLION, 3, 3),
        _ => SeriesStyle {
            color: EXTRA_COLORS[index % EXTRA_COLORS.len()],
            line: LINES[index % LINES.len()],
            width: 2,
            marker: MARKERS[index % MARKERS.len()],
        },
    }
}

/// The colour of a controller ([`series_style`]'s colour).
pub fn controller_color(name: &str, index: usize) -> RGBColor {
    series_style(name, index).color
}

/// `#rrggbb` of a colour, for SVG written by hand (the animation).
pub fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Viridis at 9 evenly spaced stops (matplotlib's table), linearly interpolated.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The sequential colour map of the control surfaces: `s ∈ [0, 1]` (clamped; NaN is grey).
pub fn sequential(s: f64) -> RGBColor {
    if s.is_nan() {
        return RGBColor(190, 190, 190);
    }
    let s = s.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_controllers_differ_in_colour_line_and_marker() {
        let names = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"];
        let styles: Vec<SeriesStyle> = names
            .iter()
            .enumerate()
            .map(|(i, n)| series_style(n, i))
            .collect();
        for i in 0..styles.len() {
            for j in i + 1..styles.len() {
                assert_ne!(styles[i].color, styles[j].color);
                assert_ne!(styles[i].marker, styles[j].marker);
                assert!(
                    styles[i].line != styles[j].line || styles[i].width != styles[j].width,
                    "{} and {} look alike",
                    names[i],
                    names[j]
                );
            }
        }
        // fixed whatever the position
        assert_eq!(series_style("pid", 3), series_style("pid", 0));
    }

    #[test]
    fn colour_map_ends_and_nan() {
        assert_eq!(sequential(0.0), RGBColor(68, 1, 84));
        assert_eq!(sequential(1.0), RGBColor(253, 231, 37));
        assert_eq!(sequential(2.0), sequential(1.0));
        assert_eq!(sequential(f64::NAN), RGBColor(190, 190, 190));
        assert_eq!(hex(BLUE), "#0072b2");
    }
}
