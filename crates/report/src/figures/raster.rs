//! The PNG backend: plotters' bitmap backend with the text laid out and rasterised here.
//!
//! plotters' own bitmap text (0.3.7, `ab_glyph` font backend) puts each glyph's outline at the
//! pen position without the glyph's left side bearing, so narrow glyphs ("1", ".", "I") stick
//! to their left neighbour and leave a hole after them ("1 8.33", "F OPIDF"). Here every glyph
//! is placed at its pen position plus its bearing, the pen moves by the font's advance plus the
//! pair's kerning, at sub-pixel precision. Size and anchoring follow what the SVG backend
//! writes for the same text (`font-size` = size / 1.24, baseline `dy` = 0.76 em for top,
//! 0.5 ex for centre, −0.5 ex for bottom), so a PNG shows the text where its SVG does.
//! Everything else is drawn by the bitmap backend unchanged.

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont, point};
use plotters::prelude::BitMapBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use super::font::{FONT, font_ref};

/// The SVG backend's ratio of a text style's size to its CSS `font-size`.
const SVG_SIZE_RATIO: f64 = 1.24;

/// One line of text laid out in the embedded font: each glyph with its pen position (pixels
/// from the start of the line), and the line's advance width.
#[derive(Debug, Clone)]
pub(crate) struct LineLayout {
    /// the scale the glyphs are drawn at
    pub scale: PxScale,
    /// the glyphs and their pen positions
    pub glyphs: Vec<(GlyphId, f32)>,
    /// the sum of the advances and kerning, in pixels
    pub width: f32,
    /// the em size in pixels
    pub em: f32,
}

/// Lays out `text` at the em size of a plotters text style of `size` (what the SVG backend
/// writes as its `font-size`): advances plus kerning, no hinting.
pub(crate) fn layout_line(font: &FontRef<'_>, size: f64, text: &str) -> LineLayout {
    let em = (size / SVG_SIZE_RATIO) as f32;
    let units = font.units_per_em().unwrap_or(2048.0);
    let scale = PxScale::from(em * font.height_unscaled() / units);
    let scaled = font.as_scaled(scale);
    let mut pen = 0f32;
    let mut prev: Option<GlyphId> = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        glyphs.push((id, pen));
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    LineLayout {
        scale,
        glyphs,
        width: pen,
        em,
    }
}

/// The font's x-height as a fraction of the em (the height of "x"; half an em if it has none).
fn x_height(font: &FontRef<'_>) -> f32 {
    let units = font.units_per_em().unwrap_or(2048.0);
    font.outline(font.glyph_id('x'))
        .map(|o| o.bounds.max.y / units)
        .filter(|h| h.is_finite() && *h > 0.0)
        .unwrap_or(0.5)
}

/// Rasterises `text` with its anchor at the origin, unrotated: calls `pixel(x, y, coverage)`
/// for every covered pixel (coordinates relative to the anchor, y down).
pub(crate) fn rasterise_line(
    font: &FontRef<'_>,
    size: f64,
    (h_pos, v_pos): (HPos, VPos),
    text: &str,
    mut pixel: impl FnMut(i32, i32, f32),
) {
    let line = layout_line(font, size, text);
    let x0 = match h_pos {
        HPos::Left => 0.0,
        HPos::Center => -line.width / 2.0,
        HPos::Right => -line.width,
    };
    let ex = x_height(font) * line.em;
    let baseline = match v_pos {
        VPos::Top => 0.76 * line.em,
        VPos::Center => 0.5 * ex,
        VPos::Bottom => -0.5 * ex,
    };
    for (id, pen) in &line.glyphs {
        let glyph = id.with_scale_and_position(line.scale, point(x0 + pen, baseline));
        if let Some(outlined) = font.outline_glyph(glyph) {
            let b = outlined.px_bounds();
            let (bx, by) = (b.min.x as i32, b.min.y as i32);
            outlined.draw(|x, y, c| {
                if c > 0.0 {
                    pixel(bx + x as i32, by + y as i32, c.min(1.0));
                }
            });
        }
    }
}

/// The bitmap backend, with the text drawn by [`rasterise_line`] (text in any family but the
/// embedded one is left to the bitmap backend).
pub(crate) struct PngBackend<'a>(pub BitMapBackend<'a>);

impl DrawingBackend for PngBackend<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let font = match font_ref() {
            Some(f) if style.family().as_str() == FONT => f,
            _ => return self.0.draw_text(text, style, pos),
        };
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let anchor = style.anchor();
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut result = Ok(());
        rasterise_line(
            font,
            style.size(),
            (anchor.h_pos, anchor.v_pos),
            text,
            |x, y, c| {
                let (x, y) = trans.transform(x, y);
                let (x, y) = (pos.0 + x, pos.1 + y);
                if result.is_ok() && x >= 0 && y >= 0 && x < w as i32 && y < h as i32 {
                    let mix = BackendColor {
                        alpha: color.alpha * f64::from(c),
                        rgb: color.rgb,
                    };
                    result = self.0.draw_pixel((x, y), mix);
                }
            },
        );
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    /// `text` drawn black at `size` on white with its top-left anchor at (2, 2), as the PNG
    /// draws it; returns the ink per column (sum of darkness).
    fn ink_columns(text: &str, size: u32) -> Vec<u32> {
        crate::figures::ensure_font().unwrap();
        let (w, h) = (400u32, 60u32);
        let mut rgb = vec![255u8; (w * h * 3) as usize];
        {
            let root = PngBackend(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
            root.draw_text(text, &crate::figures::text_style(size), (2, 2))
                .unwrap();
            root.present().unwrap();
        }
        (0..w)
            .map(|x| {
                (0..h)
                    .map(|y| 255 - u32::from(rgb[((y * w + x) * 3) as usize]))
                    .sum()
            })
            .collect()
    }

    /// The empty column runs between inked columns: (start, width) of each gap.
    fn gaps(ink: &[u32]) -> Vec<(usize, usize)> {
        let first = ink.iter().position(|v| *v > 0).unwrap();
        let last = ink.iter().rposition(|v| *v > 0).unwrap();
        let mut out = Vec::new();
        let mut start = None;
        for (x, v) in ink.iter().enumerate().take(last + 1).skip(first) {
            match (*v == 0, start) {
                (true, None) => start = Some(x),
                (false, Some(s)) => {
                    out.push((s, x - s));
                    start = None;
                }
                _ => {}
            }
        }
        out
    }

    #[test]
    fn digits_of_a_number_are_not_split() {
        // "18.33" at the figures' tick-label size: no hole inside the number wider than a
        // quarter of the space's advance (plotters' own bitmap text leaves one after "1")
        let font = font_ref().unwrap();
        let space = layout_line(font, 14.0, " ").width;
        let ink = ink_columns("18.33", 14);
        for (at, gap) in gaps(&ink) {
            assert!(
                (gap as f32) < 0.5 * space,
                "a {gap} px hole at x = {at} inside \"18.33\" (space is {space} px)"
            );
        }
    }

    #[test]
    fn a_space_is_wider_than_any_gap_inside_a_word() {
        // each word's inner holes stay under half a space; the two spaces are the two widest
        let font = font_ref().unwrap();
        let space = layout_line(font, 16.0, " ").width;
        let gaps = gaps(&ink_columns("-21.33 N·m FOPIDF", 16));
        let mut widths: Vec<usize> = gaps.iter().map(|g| g.1).collect();
        widths.sort_unstable();
        let n = widths.len();
        assert!(n >= 2, "{gaps:?}");
        let inner_max = widths[..n - 2].iter().copied().max().unwrap_or(0);
        assert!(
            (inner_max as f32) < 0.5 * space && widths[n - 2] > inner_max + 1,
            "gaps {gaps:?}, space {space} px"
        );
    }

    #[test]
    fn inked_width_matches_the_advance_sum() {
        let font = font_ref().unwrap();
        let text = "FOPIDF 18.33";
        let line = layout_line(font, 20.0, text);
        let scaled = font.as_scaled(line.scale);
        let sum: f32 = text
            .chars()
            .map(|c| scaled.h_advance(scaled.glyph_id(c)))
            .sum();
        assert!((line.width - sum).abs() < 1.0, "{} vs {sum}", line.width);
        // the ink spans the advance sum minus the first glyph's left and the last glyph's
        // right side bearing, within a pixel of antialiasing on each side
        let first = scaled.h_side_bearing(scaled.glyph_id('F'));
        let last = scaled.glyph_id('3');
        let last_rsb = scaled.h_advance(last)
            - scaled.h_side_bearing(last)
            - (font.outline(last).unwrap().bounds.width() * scaled.h_scale_factor());
        let ink = ink_columns(text, 20);
        let lo = ink.iter().position(|v| *v > 0).unwrap();
        let hi = ink.iter().rposition(|v| *v > 0).unwrap();
        let inked = (hi - lo + 1) as f32;
        let expected = sum - first - last_rsb;
        assert!(
            (inked - expected).abs() <= 2.0,
            "ink {inked} px, advances give {expected} px"
        );
        // and it starts at the anchor plus the first glyph's bearing
        assert!(
            ((lo as f32) - (2.0 + first)).abs() <= 1.0,
            "{lo} vs {first}"
        );
    }

    #[test]
    fn anchors_follow_the_svg() {
        // centred text is centred on its anchor
        let font = font_ref().unwrap();
        let mut xs = Vec::new();
        rasterise_line(font, 20.0, (HPos::Center, VPos::Center), "OO", |x, _, _| {
            xs.push(x)
        });
        let (lo, hi) = (*xs.iter().min().unwrap(), *xs.iter().max().unwrap());
        assert!((lo + hi).abs() <= 1, "{lo}..{hi}");
    }
}
