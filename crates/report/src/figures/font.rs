//! The embedded font every figure's text is drawn in.

use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::ReportError;

/// The embedded font (DejaVu Sans 2.37, see `assets/fonts/LICENSE-DejaVu.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The family name the font is registered under; every text of a figure uses it.
const FONT: &str = "sans-serif";

/// Registers the embedded font with plotters once per process, under the family
/// `"sans-serif"` every figure's text uses (for figures drawn outside this crate too).
pub fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ReportError::Font {
            name: "DejaVuSans.ttf",
        })
    }
}

/// The style of every text of a figure: the embedded font, black.
pub(crate) fn text_style(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}
