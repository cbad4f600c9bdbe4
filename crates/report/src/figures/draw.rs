//! Drawing a [`FigureSpec`], generic over the backend (SVG or bitmap).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{bounds, decade_label, equal_aspect, padded, tick_formatter};
use super::chart::Drawn;
use super::font::text_style;
use super::legend::draw_legend;
use super::line::{clip_y, draw_line, draw_line_markers, draw_marker};
use super::spec::{FigureSpec, LEGEND_WIDTH, MARGIN, X_LABEL_AREA, Y_LABEL_AREA};

pub(super) fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &FigureSpec,
) -> Drawn {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let body = root.titled(&spec.title, text_style(18)).map_err(s)?;
    let (w, _) = body.dim_in_pixel();
    let (plots, legend) = body.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    draw_legend(&legend, &spec.legend, &spec.legend_notes)?;
    let n = spec.panels.len().max(1);
    let areas = plots.split_evenly((n, 1));
    let x_range = if spec.equal_aspect {
        None
    } else {
        Some(bounds(
            spec.panels.iter().flat_map(|p| p.lines.iter()),
            |p| p.0,
        ))
    };
    for (i, (panel, area)) in spec.panels.iter().zip(areas.iter()).enumerate() {
        let last = i + 1 == n;
        let (xr, yr) = if spec.equal_aspect {
            let x = padded(bounds(panel.lines.iter(), |p| p.0), 0.05);
            let y = padded(bounds(panel.lines.iter(), |p| p.1), 0.05);
            // measure the plotting area exactly: building a chart draws nothing
            let probe = ChartBuilder::on(area)
                .margin(MARGIN)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(s)?;
            let (pw, ph) = probe.plotting_area().dim_in_pixel();
            equal_aspect(x, y, pw, ph)
        } else {
            let x = x_range.unwrap_or((0.0, 1.0));
            let y = match panel.y_range {
                Some(r) if panel.log_y => r,
                Some(r) => padded(r, 0.03),
                None => padded(bounds(panel.lines.iter(), |p| p.1), 0.05),
            };
            (x, y)
        };
        let mut chart = ChartBuilder::on(area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(s)?;
        let x_fmt = tick_formatter(xr);
        let lin_fmt = tick_formatter(yr);
        let log_fmt = |v: &f64| decade_label(*v);
        let y_fmt: &dyn Fn(&f64) -> String = if panel.log_y { &log_fmt } else { &lin_fmt };
        let mut mesh = chart.configure_mesh();
        mesh.label_style(text_style(13))
            .axis_desc_style(text_style(14))
            .max_light_lines(if panel.log_y { 0 } else { 1 })
            .light_line_style(RGBColor(242, 242, 242))
            .bold_line_style(RGBColor(215, 215, 215))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .y_desc(panel.y_desc.as_str());
        if panel.log_y {
            // one tick per decade: the range is whole decades
            mesh.y_labels(((yr.1 - yr.0).round() as usize + 1).max(2));
        }
        if last || spec.equal_aspect {
            mesh.x_desc(spec.x_desc.as_str());
        }
        mesh.draw().map_err(s)?;
        for line in &panel.lines {
            match panel.y_range {
                Some((lo, hi)) if !panel.log_y => {
                    for piece in clip_y(&line.points, lo, hi) {
                        draw_line(&mut chart, &piece, line.look)?;
                    }
                }
                _ => draw_line(&mut chart, &line.points, line.look)?,
            }
        }
        for line in &panel.lines {
            draw_line_markers(&mut chart, &line.points, line.look, panel.y_range)?;
        }
        for m in &panel.marks {
            if let Some((marker, _)) = m.look.marker {
                draw_marker(&mut chart, m.at, marker, m.look.color, 6)?;
            }
        }
        if !panel.notes.is_empty() {
            let (pw, _) = chart.plotting_area().dim_in_pixel();
            let origin = chart.plotting_area().get_base_pixel();
            let (aw, _) = area.get_base_pixel();
            let _ = aw;
            let longest = panel
                .notes
                .iter()
                .map(|t| t.chars().count())
                .max()
                .unwrap_or(0) as i32;
            let box_w = (7 * longest + 12).min(pw as i32);
            let x0 = origin.0 + pw as i32 - box_w - 4;
            let y0 = origin.1 + 4;
            let h = 16 * panel.notes.len() as i32 + 6;
            root.draw(&Rectangle::new(
                [(x0, y0), (x0 + box_w, y0 + h)],
                WHITE.mix(0.85).filled(),
            ))
            .map_err(s)?;
            for (k, t) in panel.notes.iter().enumerate() {
                root.draw(&Text::new(
                    t.clone(),
                    (x0 + 6, y0 + 4 + 16 * k as i32),
                    text_style(12),
                ))
                .map_err(s)?;
            }
        }
    }
    root.present().map_err(s)?;
    Ok(())
}
