//! PNG figures with plotters (bitmap backend, text through ab_glyph with the DejaVu Sans font
//! embedded from the `dejavu` crate, so no fontconfig/freetype and no system font is needed).
//!
//! A figure is a vertical stack of [`Panel`]s sharing the time axis; each panel has its own
//! time window (for zoomed views), y label with units, and legend.
//!
//! Speed: a curve is decimated before drawing to the samples that decide its pixels: per pixel
//! column (the chart's own mapping of the sample times) the first, the lowest, the highest and
//! the last sample, in time order (M4 aggregation). The pixels a 1-px curve covers inside a
//! column are the vertical span between its lowest and highest sample there, and the segment
//! into the next column starts at the column's last sample: the decimated curve paints the
//! same pixels (the 2-px reference, drawn as one polygon, may differ by a pixel at the
//! edges). The picture is rendered into memory and written as an 8-bit RGB PNG with the `png`
//! crate's fast compression (fdeflate) and the `Paeth` filter: about 10x faster than the
//! default deflate with adaptive filtering, and for these mostly white figures about as
//! small (the demo's 16 figures: 7.2 MB, 7.0 MB with the default); the pixels are the same.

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

/// How a panel's y axis is scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YAxis {
    /// Linear, spanning every finite value of every series in the window (5 % margin).
    Auto,
    /// Linear, spanning the FIRST series (the reference) in the window, widened by `below`
    /// and `above` times its range; curves outside are clipped at the panel's edge.
    Reference {
        /// Margin under the reference, as a fraction of its range.
        below: f64,
        /// Margin over the reference (room for the legend), as a fraction of its range.
        above: f64,
    },
    /// Base-10 logarithmic, spanning the positive finite values (non-positive ones are not
    /// drawn).
    Log,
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
    /// Draw the first series as the reference (truth): black, thick, on top, first in the legend.
    pub first_is_reference: bool,
    /// Y-axis scaling.
    pub y_axis: YAxis,
    /// Legend lines without a curve, after the curves' entries (e.g. what was left out, why).
    pub notes: Vec<String>,
    /// The y range is computed from the samples at `t ≥` this time only (e.g. after a filter
    /// start-up transient); curves are still drawn over the whole window.
    pub scale_from: Option<f64>,
}

/// A vertical line at `time` on every panel of a figure, with a legend entry (e.g. when a
/// sensor fault started, when it was detected).
#[derive(Debug, Clone)]
pub struct Marker {
    /// Where \[s\].
    pub time: f64,
    /// Legend text.
    pub label: String,
    /// Its colour, `(r, g, b)`.
    pub rgb: (u8, u8, u8),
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
    plot_panels_marked(path, time, panels, &[], width, panel_height)
}

/// [`plot_panels`] with `markers` drawn on every panel.
pub fn plot_panels_marked(
    path: &Path,
    time: &[f64],
    panels: &[Panel],
    markers: &[Marker],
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
    let pixels = render(time, panels, markers, width, panel_height, true).map_err(err)?;
    write_png(path, &pixels, width, height).map_err(|e| err(e.to_string()))
}

/// Draws `panels` as [`plot_panels`] does, into an RGB buffer (3 bytes per pixel, row-major,
/// `width` × (`panel_height` · n) pixels) instead of a file.
pub fn render_panels(
    time: &[f64],
    panels: &[Panel],
    width: u32,
    panel_height: u32,
) -> Result<Vec<u8>, String> {
    render_panels_with(time, panels, width, panel_height, true)
}

/// [`render_panels`], with (`decimate`, as [`plot_panels`] draws) or without the M4
/// decimation of the curves (every sample drawn: the reference picture).
pub fn render_panels_with(
    time: &[f64],
    panels: &[Panel],
    width: u32,
    panel_height: u32,
    decimate: bool,
) -> Result<Vec<u8>, String> {
    render(time, panels, &[], width, panel_height, decimate)
}

fn render(
    time: &[f64],
    panels: &[Panel],
    markers: &[Marker],
    width: u32,
    panel_height: u32,
    decimate: bool,
) -> Result<Vec<u8>, String> {
    register_font();
    if time.is_empty() || panels.is_empty() {
        return Err("nothing to plot".into());
    }
    let height = panel_height * panels.len() as u32;
    // White background (what filling the root area with WHITE paints).
    let mut pixels = vec![255u8; 3 * width as usize * height as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        let areas = root.split_evenly((panels.len(), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, time, panel, markers, decimate)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(pixels)
}

/// Writes an 8-bit RGB PNG (fast compression, `Paeth` filter).
fn write_png(path: &Path, rgb: &[u8], width: u32, height: u32) -> std::io::Result<()> {
    let file = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::FilterType::Paeth);
    enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(rgb).map_err(std::io::Error::other)?;
    w.finish().map_err(std::io::Error::other)
}

/// M4 decimation (see the module docs): of the samples `k` with `keep(values[k])`, keeps per
/// run of equal pixel column `xs[k]` the first, the lowest, the highest and the last one, in
/// time order, appending their indices to `out`. The y mapping of a chart is monotonic, so the
/// lowest and highest values are the samples at the column's pixel extremes.
pub fn decimate_m4(xs: &[i32], values: &[f64], keep: impl Fn(f64) -> bool, out: &mut Vec<usize>) {
    assert_eq!(xs.len(), values.len());
    // The current column: its pixel x and first, lowest, highest, last sample.
    let mut col: Option<(i32, [usize; 4])> = None;
    let flush = |c: [usize; 4], out: &mut Vec<usize>| {
        let mut c = c;
        c.sort_unstable();
        let mut prev = usize::MAX;
        for k in c {
            if k != prev {
                out.push(k);
                prev = k;
            }
        }
    };
    for (k, (&x, &v)) in xs.iter().zip(values).enumerate() {
        if !keep(v) {
            continue;
        }
        match &mut col {
            Some((cx, c)) if *cx == x => {
                if v < values[c[1]] {
                    c[1] = k;
                }
                if v > values[c[2]] {
                    c[2] = k;
                }
                c[3] = k;
            }
            _ => {
                if let Some((_, c)) = col {
                    flush(c, out);
                }
                col = Some((x, [k; 4]));
            }
        }
    }
    if let Some((_, c)) = col {
        flush(c, out);
    }
}

/// The y range of a panel over samples `lo..hi`.
fn y_range(panel: &Panel, time: &[f64], lo: usize, hi: usize) -> (f64, f64) {
    let lo = match panel.scale_from {
        Some(t) => {
            let from = time.partition_point(|&x| x < t).max(lo);
            if from + 1 < hi { from } else { lo }
        }
        None => lo,
    };
    let scaled = match panel.y_axis {
        YAxis::Reference { .. } => &panel.series[..1.min(panel.series.len())],
        YAxis::Auto | YAxis::Log => &panel.series[..],
    };
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in scaled {
        for &v in s.values.get(lo..hi.min(s.values.len())).unwrap_or(&[]) {
            if v.is_finite() && (panel.y_axis != YAxis::Log || v > 0.0) {
                ymin = ymin.min(v);
                ymax = ymax.max(v);
            }
        }
    }
    if panel.y_axis == YAxis::Log {
        if !ymin.is_finite() {
            return (1e-3, 1.0);
        }
        // Whole decades around the data, one more on top for the legend.
        let (a, b) = (ymin.log10().floor(), ymax.log10().ceil() + 1.0);
        return (10f64.powf(a), 10f64.powf(b));
    }
    if !ymin.is_finite() {
        return (-1.0, 1.0);
    }
    let (below, above) = match panel.y_axis {
        YAxis::Reference { below, above } => (below, above),
        _ => (0.05, 0.05),
    };
    if ymax > ymin {
        let r = ymax - ymin;
        (ymin - below * r, ymax + above * r)
    } else {
        let pad = 0.5 * ymin.abs().max(1e-9);
        (ymin - pad, ymax + pad)
    }
}

fn style_of(panel: &Panel, i: usize) -> ShapeStyle {
    if panel.first_is_reference && i == 0 {
        ShapeStyle::from(&BLACK).stroke_width(2)
    } else {
        let k = if panel.first_is_reference { i - 1 } else { i };
        ShapeStyle::from(&COLORS[k % COLORS.len()]).stroke_width(1)
    }
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    time: &[f64],
    panel: &Panel,
    markers: &[Marker],
    decimate: bool,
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
    let (ymin, ymax) = y_range(panel, time, lo, hi);
    let x1 = if t1 > t0 { t1 } else { t0 + 1e-9 };
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80);
    if panel.y_axis == YAxis::Log {
        let mut chart = builder
            .build_cartesian_2d(t0..x1, (ymin..ymax).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(panel.y_label.as_str())
            .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(|e| e.to_string())?;
        let keep = |v: f64| v.is_finite() && v > 0.0;
        draw_curves(&mut chart, time, lo..hi, panel, ymin, decimate, keep)?;
        draw_markers(&mut chart, markers, (t0, t1), (ymin, ymax))?;
        finish_legend(&mut chart, panel, markers)
    } else {
        let mut chart = builder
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
        // Curves beyond the axis range are clipped at the plotting area's edge.
        draw_curves(
            &mut chart,
            time,
            lo..hi,
            panel,
            ymin,
            decimate,
            f64::is_finite,
        )?;
        draw_markers(&mut chart, markers, (t0, t1), (ymin, ymax))?;
        finish_legend(&mut chart, panel, markers)
    }
}

/// Legend entries first (reference, then the other series in order, then notes), then the
/// curves back to front so that the reference ends up on top and the first-listed series
/// over the later ones.
fn draw_curves<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    time: &[f64],
    span: std::ops::Range<usize>,
    panel: &Panel,
    y_probe: f64,
    decimate: bool,
    keep: impl Fn(f64) -> bool + Copy,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for i in 0..panel.series.len() {
        let style = style_of(panel, i);
        chart
            .draw_series(LineSeries::new(std::iter::empty::<(f64, f64)>(), style))
            .map_err(|e| e.to_string())?
            .label(panel.series[i].label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    for note in &panel.notes {
        chart
            .draw_series(LineSeries::new(
                std::iter::empty::<(f64, f64)>(),
                ShapeStyle::from(&WHITE),
            ))
            .map_err(|e| e.to_string())?
            .label(note.as_str())
            .legend(|(x, y)| EmptyElement::at((x, y)));
    }
    // The pixel column of every sample time (the x mapping does not depend on y).
    let (lo, hi) = (span.start, span.end);
    let xs: Vec<i32> = time[lo..hi]
        .iter()
        .map(|&t| chart.backend_coord(&(t, y_probe)).0)
        .collect();
    let (mut kept, mut pts) = (Vec::new(), Vec::new());
    for i in (0..panel.series.len()).rev() {
        let s = &panel.series[i];
        let end = hi.min(s.values.len());
        let start = lo.min(end);
        kept.clear();
        if decimate {
            decimate_m4(&xs[..end - start], &s.values[start..end], keep, &mut kept);
        } else {
            kept.extend((0..end - start).filter(|&k| keep(s.values[start + k])));
        }
        pts.clear();
        pts.extend(kept.iter().map(|&k| (time[start + k], s.values[start + k])));
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), style_of(panel, i)))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The markers inside the window as vertical lines over the panel's y range, each with its
/// legend entry.
fn draw_markers<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    markers: &[Marker],
    (t0, t1): (f64, f64),
    (ymin, ymax): (f64, f64),
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for m in markers.iter().filter(|m| m.time >= t0 && m.time <= t1) {
        let style = ShapeStyle::from(&RGBColor(m.rgb.0, m.rgb.1, m.rgb.2)).stroke_width(2);
        chart
            .draw_series(LineSeries::new([(m.time, ymin), (m.time, ymax)], style))
            .map_err(|e| e.to_string())?
            .label(m.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    Ok(())
}

fn finish_legend<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    panel: &Panel,
    markers: &[Marker],
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if panel.series.is_empty() && panel.notes.is_empty() && markers.is_empty() {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())
}
