//! PNG figures with plotters (bitmap backend, text through ab_glyph with the DejaVu Sans font
//! embedded from the `dejavu` crate, so no fontconfig/freetype and no system font is needed).
//!
//! A figure is a vertical stack of [`Panel`]s sharing the time axis; each panel has its own
//! time window (for zoomed views), y label with units, and legend.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

/// A labelled time series.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// One value per time sample.
    pub values: Vec<f64>,
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// Y-axis description with units, e.g. `q̇ (rad/s)`.
    pub y_label: String,
    /// Time window `[t0, t1]` to show (whole run when `None`).
    pub window: Option<(f64, f64)>,
    /// The curves; the first is drawn black and thicker when `first_is_reference`.
    pub series: Vec<Series>,
    /// Draw the first series as the reference (truth).
    pub first_is_reference: bool,
}

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("plot {path}: {message}")]
pub struct PlotError {
    /// The PNG file.
    pub path: String,
    /// What failed.
    pub message: String,
}

const FONT: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_err()
        {
            log::warn!("could not register the embedded DejaVu Sans font; plots may lack text");
        }
    });
}

const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(240, 228, 66),
];

/// Draws `panels` stacked vertically into a PNG of `width` × (`panel_height` · n) pixels.
pub fn plot_panels(
    path: &Path,
    time: &[f64],
    panels: &[Panel],
    width: u32,
    panel_height: u32,
) -> Result<(), PlotError> {
    register_font();
    let err = |e: String| PlotError {
        path: path.display().to_string(),
        message: e,
    };
    if time.is_empty() || panels.is_empty() {
        return Err(err("nothing to plot".into()));
    }
    let height = panel_height * panels.len() as u32;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, time, panel).map_err(err)?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    time: &[f64],
    panel: &Panel,
) -> Result<(), String> {
    let (t0, t1) = panel.window.unwrap_or((time[0], time[time.len() - 1]));
    let lo = time.partition_point(|&t| t < t0);
    let hi = time.partition_point(|&t| t <= t1);
    if hi <= lo {
        return Err(format!(
            "panel {:?}: empty time window [{t0}, {t1}]",
            panel.title
        ));
    }
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    // With a reference curve the axis follows it (estimates far off, such as a raw finite
    // difference, are clipped rather than flattening everything else).
    let scaled = if panel.first_is_reference {
        &panel.series[..1.min(panel.series.len())]
    } else {
        &panel.series[..]
    };
    for s in scaled {
        for &v in s.values.get(lo..hi).unwrap_or(&[]) {
            if v.is_finite() {
                ymin = ymin.min(v);
                ymax = ymax.max(v);
            }
        }
    }
    if !ymin.is_finite() {
        (ymin, ymax) = (-1.0, 1.0);
    }
    let pad = if ymax > ymin {
        0.05 * (ymax - ymin)
    } else {
        0.5 * ymin.abs().max(1e-9)
    };
    let (ymin, ymax) = (ymin - pad, ymax + pad);
    let x1 = if t1 > t0 { t1 } else { t0 + 1e-9 };

    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(t0..x1, ymin..ymax)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(|e| e.to_string())?;
    // Draw back to front: in reverse order, so the first series (the reference, when there is
    // one) ends up on top and the first-listed estimates over the later ones.
    let draw_order = (0..panel.series.len()).rev();
    for i in draw_order {
        let s = &panel.series[i];
        let (color, stroke) = if panel.first_is_reference && i == 0 {
            (BLACK, 2)
        } else {
            let k = if panel.first_is_reference { i - 1 } else { i };
            (COLORS[k % COLORS.len()], 1)
        };
        let style = ShapeStyle::from(&color).stroke_width(stroke);
        let pts = time[lo..hi]
            .iter()
            .zip(&s.values[lo.min(s.values.len())..hi.min(s.values.len())])
            .filter(|(_, v)| v.is_finite())
            .map(|(&t, &v)| (t, v));
        chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(|e| e.to_string())?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}
