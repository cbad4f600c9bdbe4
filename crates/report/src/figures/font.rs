//! The embedded font every figure's text is drawn in.

use std::sync::OnceLock;

use ab_glyph::FontRef;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::ReportError;

/// The embedded font (DejaVu Sans 2.37, see `assets/fonts/LICENSE-DejaVu.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The family name the font is registered under; every text of a figure uses it.
pub(crate) const FONT: &str = "sans-serif";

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

/// The embedded font parsed for the PNG text rasteriser (`super::raster`); `None` only if the
/// embedded file does not parse (then [`ensure_font`] fails too).
pub(crate) fn font_ref() -> Option<&'static FontRef<'static>> {
    static PARSED: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    PARSED
        .get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
}
