//! PNG line/marker charts on top of `plotters`, with an embedded font.
//!
//! Scene code only fills the plain data structs [`Chart`] and [`Series`];
//! everything `plotters`-specific lives in this file.

use super::{ensure_parent, ReportError};
use plotters::chart::SeriesAnno;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::ComposedElement;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Solid line.
    Line,
    /// Dashed line.
    Dashed,
    /// Markers only (shape chosen per series).
    Markers,
    /// Solid line with markers at the points.
    LineMarkers,
}

/// One data series. Non-finite points (and, on a log axis, points with a
/// coordinate `<= 0`) are skipped; lines are broken at skipped points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label; an empty label gives no legend entry.
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// The group of the figure's CSV the series is drawn from — text values that its rows
    /// carry together (a `model`, or a `model` and a `method`) — when the legend label is not
    /// that value itself; empty: the label. See [`super::figure`].
    pub group: Vec<String>,
    /// A reading aid, not a result: a level or a bound (ω² = 0, a 0.1 % target) drawn as a
    /// horizontal or vertical line, with a legend entry but no CSV group.
    pub guide: bool,
}

/// One chart panel.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    /// Axis label, including units, e.g. `"stretch λ [-]"`.
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed x range; `None` = automatic with 5 % margin.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` = automatic with 5 % margin.
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic x axis (base 10).
    pub log_x: bool,
    /// Logarithmic y axis (base 10): give the values themselves, not their logarithms.
    pub log_y: bool,
    /// Same data units per pixel on both axes (the smaller range is extended symmetrically, or
    /// upward only if that axis has a fixed range: its lower end stays where it was set).
    /// Ignored when `log_x` or `log_y` is set.
    pub equal_aspect: bool,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            group: Vec::new(),
            guide: false,
        }
    }

    /// A reading aid: the horizontal line y = `level` over `x` (an ω² = 0, a target error).
    pub fn level(label: impl Into<String>, level: f64, x: (f64, f64)) -> Self {
        Series {
            guide: true,
            ..Series::new(label, vec![(x.0, level), (x.1, level)], Style::Dashed)
        }
    }

    /// A reading aid: the vertical line x = `at` over `y` (a bound, a critical value).
    pub fn bound(label: impl Into<String>, at: f64, y: (f64, f64)) -> Self {
        Series {
            guide: true,
            ..Series::new(label, vec![(at, y.0), (at, y.1)], Style::Dashed)
        }
    }

    /// The same series, naming the CSV group (a value of a text column) it is drawn from.
    pub fn of_group(self, group: impl Into<String>) -> Self {
        self.of_groups([group])
    }

    /// The same series, naming the text values that its CSV rows carry together.
    pub fn of_groups<S: Into<String>>(mut self, values: impl IntoIterator<Item = S>) -> Self {
        self.group = values.into_iter().map(Into::into).collect();
        self
    }
}

impl Chart {
    /// Chart with automatic linear ranges and the given series.
    pub fn with_series(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Chart {
            series,
            ..Chart::new(title, x_label, y_label)
        }
    }

    /// Chart with automatic linear ranges and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            log_x: false,
            log_y: false,
            equal_aspect: false,
        }
    }
}

/// Panel size in pixels (one chart).
pub const PANEL_SIZE: (u32, u32) = (900, 650);

const FAMILY: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Register the embedded DejaVu Sans as "sans-serif" with plotters' ab_glyph
/// font table (once per process).
fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "embedded font assets/DejaVuSans.ttf could not be parsed".to_string())
        })
        .clone()
        .map_err(ReportError::Plot)
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for ReportError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        ReportError::Plot(e.to_string())
    }
}

/// Fixed palette (Tableau-like), readable on white.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),  // blue
    RGBColor(214, 39, 40),   // red
    RGBColor(44, 160, 44),   // green
    RGBColor(255, 127, 14),  // orange
    RGBColor(148, 103, 189), // purple
    RGBColor(140, 86, 75),   // brown
    RGBColor(23, 190, 207),  // cyan
    RGBColor(40, 40, 40),    // near black
];

const LINE_WIDTH: u32 = 2;
const MARKER_SIZE: i32 = 5;

/// Write one chart as a PNG of [`PANEL_SIZE`] pixels. Parent directories are created.
pub fn write_png(path: &Path, chart: &Chart) -> Result<(), ReportError> {
    write_png_grid(path, std::slice::from_ref(chart), 1)
}

/// Write several charts as panels of one PNG, `columns` panels per row
/// (each panel [`PANEL_SIZE`] pixels). Parent directories are created.
pub fn write_png_grid(path: &Path, charts: &[Chart], columns: usize) -> Result<(), ReportError> {
    if charts.is_empty() {
        return Err(ReportError::Plot("no charts to draw".into()));
    }
    let columns = columns.clamp(1, charts.len());
    let rows = charts.len().div_ceil(columns);
    ensure_font()?;
    ensure_parent(path)?;
    let size = (PANEL_SIZE.0 * columns as u32, PANEL_SIZE.1 * rows as u32);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((rows, columns));
    for (area, chart) in panels.iter().zip(charts) {
        draw_panel(area, chart)?;
    }
    root.present()?;
    Ok(())
}

/// Points of a series that can be drawn, split into runs at skipped points.
fn drawable_runs(s: &Series, (log_x, log_y): (bool, bool)) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for &(x, y) in &s.points {
        if x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0) {
            cur.push((x, y));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Automatic (lo, hi) with 5 % margin, or the given range (validated).
fn axis_range(
    given: Option<(f64, f64)>,
    values: impl Iterator<Item = f64>,
    log: bool,
    name: &str,
) -> Result<(f64, f64), ReportError> {
    if let Some((a, b)) = given {
        if !a.is_finite() || !b.is_finite() {
            return Err(ReportError::Plot(format!("{name} range is not finite")));
        }
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        if log && lo <= 0.0 {
            return Err(ReportError::Plot(format!(
                "log {name} range must be positive"
            )));
        }
        if lo == hi {
            return Ok(widen(lo, log));
        }
        return Ok((lo, hi));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        let v = if log { v.log10() } else { v };
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        // no data
        return Ok(if log { (1.0, 10.0) } else { (0.0, 1.0) });
    }
    let (lo, hi) = if lo == hi {
        let (a, b) = widen(lo, false);
        (a, b)
    } else {
        let m = 0.05 * (hi - lo);
        (lo - m, hi + m)
    };
    Ok(if log {
        (10f64.powf(lo), 10f64.powf(hi))
    } else {
        (lo, hi)
    })
}

/// A non-degenerate range around a single value.
fn widen(v: f64, log: bool) -> (f64, f64) {
    if log {
        (v / 2.0, v * 2.0)
    } else {
        let d = if v == 0.0 { 1.0 } else { 0.05 * v.abs() };
        (v - d, v + d)
    }
}

/// Extend the smaller range so both axes have the same data-per-pixel scale.
/// An axis whose `keep` flag is set is extended upward only.
fn equalize(
    x: (f64, f64),
    y: (f64, f64),
    (w, h): (u32, u32),
    (keep_x, keep_y): (bool, bool),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (w.max(1) as f64, h.max(1) as f64);
    let sx = (x.1 - x.0) / w;
    let sy = (y.1 - y.0) / h;
    let extend = |r: (f64, f64), len: f64, keep: bool| {
        if keep {
            (r.0, r.0 + len)
        } else {
            let c = 0.5 * (r.0 + r.1);
            (c - 0.5 * len, c + 0.5 * len)
        }
    };
    if sx > sy {
        (x, extend(y, sx * h, keep_y))
    } else {
        (extend(x, sy * w, keep_x), y)
    }
}

/// Whether a linear axis on [lo, hi] gets exponent-notation labels
/// (decided once per axis so all labels look alike).
fn axis_sci(lo: f64, hi: f64) -> bool {
    let m = lo.abs().max(hi.abs());
    !(1e-2..1e5).contains(&m)
}

/// Tick label: value rounded to ~5 significant digits of the axis span,
/// trailing zeros removed, exponent notation if `sci`.
fn fmt_tick(v: f64, span: f64, sci: bool) -> String {
    let span = if span > 0.0 && span.is_finite() {
        span
    } else {
        v.abs().max(1.0)
    };
    if v.abs() <= span * 1e-9 {
        return "0".into();
    }
    let decimals = (4 - span.log10().floor() as i32).clamp(0, 15) as usize;
    if sci {
        // shortest mantissa that still distinguishes neighbouring ticks (rounded by the
        // exponent format itself: fixed decimals would round 1e-16 to 0)
        let s = format!("{:.4e}", v);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{e}")
    } else {
        let rounded: f64 = format!("{:.*}", decimals, v).parse().unwrap_or(v);
        format!("{}", rounded)
    }
}

type Px = (i32, i32);
type Pt = (f64, f64);

/// Marker shape for the k-th series with markers, in pixels around (0, 0):
/// (filled polygon, outline polyline). Eight distinct shapes.
fn marker_shape(k: usize) -> (Vec<Px>, Vec<Px>) {
    let s = MARKER_SIZE;
    let circle: Vec<Px> = (0..=16)
        .map(|i| {
            let t = i as f64 / 16.0 * std::f64::consts::TAU;
            (
                (s as f64 * t.cos()).round() as i32,
                (s as f64 * t.sin()).round() as i32,
            )
        })
        .collect();
    let h = s + 1;
    let triangle = vec![(0, -h), (h, h * 2 / 3), (-h, h * 2 / 3), (0, -h)];
    let q = s - 1;
    let square = vec![(-q, -q), (q, -q), (q, q), (-q, q), (-q, -q)];
    let diamond = vec![(0, -h), (h, 0), (0, h), (-h, 0), (0, -h)];
    let cross = vec![(-q, -q), (q, q), (0, 0), (q, -q), (-q, q)];
    match k % 8 {
        0 => (circle.clone(), circle),
        1 => (triangle.clone(), triangle),
        2 => (square.clone(), square),
        3 => (vec![], cross),
        4 => (vec![], circle),
        5 => (vec![], triangle),
        6 => (vec![], square),
        _ => (diamond.clone(), diamond),
    }
}

/// Marker element at a data (or pixel) coordinate. One concrete type for all
/// shapes: plotters' `DynElement` would force `DB: 'static`, which
/// `BitMapBackend<'a>` is not.
type MarkerElem<C, DB> = ComposedElement<C, DB, Polygon<Px>, PathElement<Px>>;

fn marker<C, DB: DrawingBackend>(k: usize, at: C, color: RGBColor) -> MarkerElem<C, DB> {
    let (fill, outline) = marker_shape(k);
    EmptyElement::at(at)
        + Polygon::new(fill, color.filled())
        + PathElement::new(outline, color.stroke_width(2))
}

/// Cut a polyline (data coordinates) into dashes of `on` pixels separated by
/// `off` pixels; `to_px` maps data to pixel coordinates. Dash ends are mapped
/// back by interpolation (geometric in x for a log axis).
fn dash_split(
    run: &[(f64, f64)],
    to_px: &dyn Fn(&Pt) -> Pt,
    (log_x, log_y): (bool, bool),
    on: f64,
    off: f64,
) -> Vec<Vec<(f64, f64)>> {
    let mix = |a: f64, b: f64, t: f64, log: bool| {
        if log {
            a * (b / a).powf(t)
        } else {
            a + t * (b - a)
        }
    };
    let lerp =
        |a: (f64, f64), b: (f64, f64), t: f64| (mix(a.0, b.0, t, log_x), mix(a.1, b.1, t, log_y));
    let mut dashes = Vec::new();
    let mut cur = Vec::new();
    let mut solid = true;
    let mut left = on; // pixels left in the current dash or gap
    if let Some(&p) = run.first() {
        cur.push(p);
    }
    for w in run.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (pa, pb) = (to_px(&a), to_px(&b));
        let len = (pb.0 - pa.0).hypot(pb.1 - pa.1);
        let mut pos = 0.0;
        while len - pos > left {
            pos += left;
            cur.push(lerp(a, b, pos / len));
            if solid {
                dashes.push(std::mem::take(&mut cur));
                left = off;
            } else {
                left = on;
            }
            solid = !solid;
        }
        left -= len - pos;
        if solid {
            cur.push(b);
        }
    }
    if solid && cur.len() > 1 {
        dashes.push(cur);
    }
    dashes
}

/// Tick values for a log axis on [lo, hi]: (labelled, grid-only).
/// plotters' own log key points label only powers of ten (and nothing below
/// the first power), which is too sparse for 1-3 decades.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let k0 = lo.log10().floor() as i32;
    let k1 = hi.log10().ceil() as i32;
    let within = |v: f64| v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12);
    let gen = |mults: &[f64], every: i32| -> Vec<f64> {
        let mut v = Vec::new();
        for k in k0..=k1 {
            if (k - k0) % every != 0 {
                continue;
            }
            for &m in mults {
                let x: f64 = format!("{m}e{k}").parse().unwrap();
                if within(x) {
                    v.push(x);
                }
            }
        }
        v
    };
    let decades = k1 - k0;
    let light = if decades <= 12 {
        gen(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1)
    } else {
        gen(&[1.0], 1)
    };
    let mut bold = gen(&[1.0], (decades / 10).max(1));
    if bold.len() < 4 {
        bold = gen(&[1.0, 2.0, 5.0], 1);
    }
    if bold.len() < 4 {
        bold = gen(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
    }
    if bold.len() < 4 {
        // less than ~half a decade: linear nice steps
        let raw = (hi - lo) / 6.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|&st| st >= raw)
            .unwrap_or(10.0 * mag);
        bold = ((lo / step).ceil() as i64..=(hi / step).floor() as i64)
            .map(|i| i as f64 * step)
            .filter(|&x| x > 0.0)
            .collect();
    }
    (bold, light)
}

fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.caption(title, (FAMILY, 26))
        .margin_top(10)
        .margin_left(15)
        .margin_bottom(10)
        .margin_right(30)
        .x_label_area_size(60)
        .y_label_area_size(90);
    b
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), ReportError>
where
    DB::ErrorType: 'static,
{
    let runs: Vec<Vec<Vec<(f64, f64)>>> = chart
        .series
        .iter()
        .map(|s| drawable_runs(s, (chart.log_x, chart.log_y)))
        .collect();
    let all = || runs.iter().flatten().flatten();
    let mut xr = axis_range(chart.x_range, all().map(|p| p.0), chart.log_x, "x")?;
    let mut yr = axis_range(chart.y_range, all().map(|p| p.1), chart.log_y, "y")?;

    // Measure the plotting area (layout does not depend on the ranges).
    let plot_px = {
        let mut b = builder(area, &chart.title);
        let cc = b.build_cartesian_2d(0f64..1f64, 0f64..1f64)?;
        cc.plotting_area().dim_in_pixel()
    };
    area.fill(&WHITE)?;

    if chart.equal_aspect && !chart.log_x && !chart.log_y {
        let keep = (chart.x_range.is_some(), chart.y_range.is_some());
        (xr, yr) = equalize(xr, yr, plot_px, keep);
    }
    let legend_pos = best_legend_corner(chart, &runs, xr, yr, plot_px);

    let log_spec = |r: (f64, f64)| {
        let (bold, light) = log_ticks(r.0, r.1);
        (r.0..r.1)
            .log_scale()
            .with_key_points(bold)
            .with_light_points(light)
    };
    match (chart.log_x, chart.log_y) {
        (true, true) => draw_series_in(area, chart, &runs, log_spec(xr), log_spec(yr), legend_pos),
        (true, false) => draw_series_in(area, chart, &runs, log_spec(xr), yr.0..yr.1, legend_pos),
        (false, true) => draw_series_in(area, chart, &runs, xr.0..xr.1, log_spec(yr), legend_pos),
        (false, false) => draw_series_in(area, chart, &runs, xr.0..xr.1, yr.0..yr.1, legend_pos),
    }
}

/// The corner whose legend-sized box covers the fewest data points.
fn best_legend_corner(
    chart: &Chart,
    runs: &[Vec<Vec<(f64, f64)>>],
    xr: (f64, f64),
    yr: (f64, f64),
    (pw, ph): (u32, u32),
) -> SeriesLabelPosition {
    let labels: Vec<&str> = chart
        .series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    let max_chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let bw = ((max_chars as f64 * 9.0 + 60.0) / pw.max(1) as f64).min(1.0);
    let bh = ((labels.len() as f64 * 24.0 + 20.0) / ph.max(1) as f64).min(1.0);
    let nx = |x: f64| {
        if chart.log_x {
            (x.log10() - xr.0.log10()) / (xr.1.log10() - xr.0.log10())
        } else {
            (x - xr.0) / (xr.1 - xr.0)
        }
    };
    let ny = |y: f64| {
        if chart.log_y {
            (y.log10() - yr.0.log10()) / (yr.1.log10() - yr.0.log10())
        } else {
            (y - yr.0) / (yr.1 - yr.0)
        }
    };
    let corners = [
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - bh),
        (SeriesLabelPosition::UpperRight, 1.0 - bw, 1.0 - bh),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        (SeriesLabelPosition::LowerRight, 1.0 - bw, 0.0),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperLeft);
    for (pos, x0, y0) in corners {
        let mut count = 0;
        for run in runs {
            for seg in run {
                // sample segments too, so sparse lines crossing the box count
                for w in seg
                    .windows(2)
                    .map(|w| (w[0], w[1]))
                    .chain(seg.first().map(|&p| (p, p)))
                {
                    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                        let px = nx(w.0 .0) + t * (nx(w.1 .0) - nx(w.0 .0));
                        let py = ny(w.0 .1) + t * (ny(w.1 .1) - ny(w.0 .1));
                        if px >= x0 && px <= x0 + bw && py >= y0 && py <= y0 + bh {
                            count += 1;
                        }
                    }
                }
            }
        }
        if count < best.0 {
            best = (count, pos);
        }
    }
    best.1
}

fn draw_series_in<DB, XR, YR>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    runs: &[Vec<Vec<(f64, f64)>>],
    x_spec: XR,
    y_spec: YR,
    legend_pos: SeriesLabelPosition,
) -> Result<(), ReportError>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    XR: AsRangedCoord<Value = f64>,
    XR::CoordDescType: ValueFormatter<f64>,
    YR: AsRangedCoord<Value = f64>,
    YR::CoordDescType: ValueFormatter<f64>,
{
    let mut b = builder(area, &chart.title);
    let mut cc = b.build_cartesian_2d(x_spec, y_spec)?;

    let (xr, yr) = (cc.x_range(), cc.y_range());
    let xspan = xr.end - xr.start;
    let yspan = yr.end - yr.start;
    let (log_x, log_y) = (chart.log_x, chart.log_y);
    let x_sci = axis_sci(xr.start, xr.end);
    let y_sci = axis_sci(yr.start, yr.end);
    // per value on a log axis: it spans several magnitudes
    let log_tick = |v: &f64| fmt_tick(*v, v.abs(), !(1e-3..1e5).contains(&v.abs()));
    let xfmt = move |v: &f64| {
        if log_x {
            log_tick(v)
        } else {
            fmt_tick(*v, xspan, x_sci)
        }
    };
    let yfmt = move |v: &f64| {
        if log_y {
            log_tick(v)
        } else {
            fmt_tick(*v, yspan, y_sci)
        }
    };
    cc.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .axis_desc_style((FAMILY, 20))
        .label_style((FAMILY, 16))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .x_labels(10)
        .y_labels(10)
        .bold_line_style(RGBColor(210, 210, 210))
        .light_line_style(RGBColor(238, 238, 238))
        .max_light_lines(4)
        .axis_style(BLACK.stroke_width(1))
        .draw()?;

    let mut any_label = false;
    let mut n_marker = 0usize;
    for (i, (s, runs)) in chart.series.iter().zip(runs).enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let line = color.stroke_width(LINE_WIDTH);
        let mk = n_marker;
        let has_markers = matches!(s.style, Style::Markers | Style::LineMarkers);
        if has_markers {
            n_marker += 1;
        }
        let label = (!s.label.is_empty()).then_some(s.label.as_str());
        any_label |= label.is_some();
        // Lines: one draw_series call per series (all runs), so one legend entry.
        match s.style {
            Style::Line | Style::LineMarkers => {
                let a = cc.draw_series(runs.iter().map(|r| PathElement::new(r.clone(), line)))?;
                if !has_markers {
                    attach_legend(a, label, s.style, mk, color);
                }
            }
            Style::Dashed => {
                // plotters' DashedPathElement (0.3.7) renders some steep
                // polylines solid, so the dashes are cut here in pixel space.
                let to_px = |p: &(f64, f64)| {
                    let (u, v) = cc.backend_coord(p);
                    (u as f64, v as f64)
                };
                let dashes: Vec<Vec<(f64, f64)>> = runs
                    .iter()
                    .flat_map(|r| dash_split(r, &to_px, (log_x, log_y), 10.0, 6.0))
                    .collect();
                let a = cc.draw_series(dashes.into_iter().map(|d| PathElement::new(d, line)))?;
                attach_legend(a, label, s.style, mk, color);
            }
            Style::Markers => {}
        }
        if has_markers {
            let pts: Vec<(f64, f64)> = runs.iter().flatten().copied().collect();
            let a = cc.draw_series(pts.into_iter().map(|p| marker(mk, p, color)))?;
            attach_legend(a, label, s.style, mk, color);
        }
    }
    if any_label {
        cc.configure_series_labels()
            .position(legend_pos)
            .margin(12)
            .legend_area_size(30)
            .label_font((FAMILY, 16))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.stroke_width(1))
            .draw()?;
    }
    Ok(())
}

/// Give a drawn series its legend label and a legend sample matching its style.
fn attach_legend<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    label: Option<&str>,
    style: Style,
    mk: usize,
    color: RGBColor,
) {
    let Some(label) = label else { return };
    anno.label(label).legend(move |(x, y)| {
        let l = color.stroke_width(LINE_WIDTH);
        let (seg1, seg2) = match style {
            Style::Line | Style::LineMarkers => (vec![(0, 0), (24, 0)], vec![]),
            Style::Dashed => (vec![(0, 0), (9, 0)], vec![(15, 0), (24, 0)]),
            Style::Markers => (vec![], vec![]),
        };
        let (fill, outline) = match style {
            Style::Markers | Style::LineMarkers => {
                let (f, o) = marker_shape(mk);
                let shift =
                    |v: Vec<Px>| v.into_iter().map(|(a, b)| (a + 12, b)).collect::<Vec<_>>();
                (shift(f), shift(o))
            }
            _ => (vec![], vec![]),
        };
        EmptyElement::at((x, y))
            + PathElement::new(seg1, l)
            + PathElement::new(seg2, l)
            + Polygon::new(fill, color.filled())
            + PathElement::new(outline, color.stroke_width(2))
    });
}

/// A categorical grid (a heat map of categories): rows × columns of cells, each filled with the
/// colour of its category and optionally labelled; empty cells stay white. A legend names the
/// categories.
#[derive(Debug, Clone)]
pub struct CategoryGrid {
    pub title: String,
    /// Row labels, top to bottom.
    pub rows: Vec<String>,
    /// Column labels, left to right.
    pub columns: Vec<String>,
    /// Category names with their RGB colours, in legend order.
    pub categories: Vec<(String, (u8, u8, u8))>,
    /// Cells: (row, column, category index, text drawn in the cell).
    pub cells: Vec<(usize, usize, usize, String)>,
    /// A note under the grid (what the colours mean, where the reasons are).
    pub note: String,
}

/// Write a [`CategoryGrid`] as a PNG (size from the grid: columns as wide as the longest cell
/// text, 44 px per row).
pub fn write_category_grid(path: &Path, grid: &CategoryGrid) -> Result<(), ReportError> {
    if grid.rows.is_empty() || grid.columns.is_empty() {
        return Err(ReportError::Plot("empty category grid".into()));
    }
    for &(r, c, k, _) in &grid.cells {
        if r >= grid.rows.len() || c >= grid.columns.len() || k >= grid.categories.len() {
            return Err(ReportError::Plot(format!(
                "grid cell ({r}, {c}, {k}) out of range"
            )));
        }
    }
    ensure_font()?;
    ensure_parent(path)?;
    let longest = grid
        .cells
        .iter()
        .flat_map(|c| c.3.lines())
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0) as i32;
    let (cw, rh) = ((7 * longest + 14).max(150), 44i32);
    let left = 8 + 9 * grid
        .rows
        .iter()
        .map(|r| r.chars().count())
        .max()
        .unwrap_or(0) as i32;
    let header_lines = grid
        .columns
        .iter()
        .map(|c| c.chars().count().div_ceil(17).max(1))
        .max()
        .unwrap_or(1) as i32;
    let top = 50 + 18 * header_lines + 10;
    let legend_h = 40;
    let w = left + cw * grid.columns.len() as i32 + 20;
    let h = top + rh * grid.rows.len() as i32 + legend_h + 40;
    let root = BitMapBackend::new(path, (w as u32, h as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = TextStyle::from((FAMILY, 24).into_font()).color(&BLACK);
    root.draw_text(&grid.title, &title, (10, 10))?;
    let label = TextStyle::from((FAMILY, 15).into_font()).color(&BLACK);
    let small = TextStyle::from((FAMILY, 12).into_font()).color(&BLACK);
    // column labels: wrapped onto up to 4 lines of ~18 characters
    for (j, c) in grid.columns.iter().enumerate() {
        let mut lines: Vec<String> = vec![String::new()];
        for word in c.split(' ') {
            let cur = lines.last_mut().expect("one line");
            if !cur.is_empty() && cur.chars().count() + word.chars().count() > 17 {
                lines.push(word.to_string());
            } else {
                if !cur.is_empty() {
                    cur.push(' ');
                }
                cur.push_str(word);
            }
        }
        let n = lines.len() as i32;
        for (l, text) in lines.iter().enumerate() {
            root.draw_text(
                text,
                &label,
                (left + cw * j as i32 + 6, top - 6 - 18 * (n - l as i32)),
            )?;
        }
    }
    for (i, r) in grid.rows.iter().enumerate() {
        root.draw_text(r, &label, (6, top + rh * i as i32 + rh / 2 - 8))?;
    }
    for &(r, c, k, ref text) in &grid.cells {
        let (x0, y0) = (left + cw * c as i32, top + rh * r as i32);
        let (cr, cg, cb) = grid.categories[k].1;
        root.draw(&Rectangle::new(
            [(x0 + 1, y0 + 1), (x0 + cw - 1, y0 + rh - 1)],
            RGBColor(cr, cg, cb).filled(),
        ))?;
        let dark = (cr as u32 + cg as u32 + cb as u32) < 330;
        let st = if dark {
            small.color(&WHITE)
        } else {
            small.clone()
        };
        for (l, line) in text.lines().take(2).enumerate() {
            root.draw_text(line, &st, (x0 + 5, y0 + 5 + 17 * l as i32))?;
        }
    }
    // grid lines
    for i in 0..=grid.rows.len() as i32 {
        let y = top + rh * i;
        root.draw(&PathElement::new(
            vec![(left, y), (left + cw * grid.columns.len() as i32, y)],
            RGBColor(180, 180, 180),
        ))?;
    }
    for j in 0..=grid.columns.len() as i32 {
        let x = left + cw * j;
        root.draw(&PathElement::new(
            vec![(x, top), (x, top + rh * grid.rows.len() as i32)],
            RGBColor(180, 180, 180),
        ))?;
    }
    // legend
    let ly = top + rh * grid.rows.len() as i32 + 14;
    let mut x = left;
    for (name, (cr, cg, cb)) in &grid.categories {
        root.draw(&Rectangle::new(
            [(x, ly), (x + 18, ly + 18)],
            RGBColor(*cr, *cg, *cb).filled(),
        ))?;
        root.draw_text(name, &label, (x + 24, ly + 1))?;
        x += 34 + 9 * name.chars().count() as i32;
    }
    root.draw_text(&grid.note, &small, (10, ly + legend_h - 4))?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join("dualfem_report_tests").join(name)
    }

    fn assert_png(p: &Path) {
        let bytes = std::fs::read(p).expect("png written");
        assert!(bytes.len() > 1000, "png too small: {}", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    }

    fn demo_chart() -> Chart {
        let xs: Vec<f64> = (0..=40).map(|i| i as f64 * 0.1).collect();
        let mut c = Chart::new(
            "Inflation of a Mooney sphere",
            "stretch λ [-]",
            "pressure p·R/H [kPa]",
        );
        c.series.push(Series::new(
            "analytic",
            xs.iter().map(|&x| (x, x.sin() + 0.5 * x)).collect(),
            Style::Line,
        ));
        c.series.push(Series::new(
            "neo-Hookean (dashed)",
            xs.iter().map(|&x| (x, 0.8 * x.sin() + 0.4 * x)).collect(),
            Style::Dashed,
        ));
        let mut fem: Vec<(f64, f64)> = xs
            .iter()
            .step_by(4)
            .map(|&x| (x, x.sin() + 0.5 * x + 0.05))
            .collect();
        fem.push((f64::NAN, 1.0)); // must be skipped
        fem.push((5.0, f64::INFINITY));
        c.series
            .push(Series::new("FEM, 16 elements", fem, Style::Markers));
        c
    }

    #[test]
    fn report_png_three_series() {
        let p = tmp("three_series.png");
        let _ = std::fs::remove_file(&p);
        write_png(&p, &demo_chart()).unwrap();
        assert_png(&p);
    }

    #[test]
    fn report_png_grid_two_panels() {
        let mut b = demo_chart();
        b.title = "Second panel: line + markers".into();
        b.series.truncate(1);
        b.series[0].style = Style::LineMarkers;
        b.series.push(Series::new(
            "tiny values",
            (0..20).map(|i| (i as f64 * 0.2, 1e-4 * i as f64)).collect(),
            Style::LineMarkers,
        ));
        let p = tmp("nested/dir/grid.png");
        let _ = std::fs::remove_file(&p);
        write_png_grid(&p, &[demo_chart(), b], 2).unwrap();
        assert_png(&p);
    }

    #[test]
    fn report_png_log_x() {
        let mut c = Chart::new(
            "Convergence",
            "number of elements N [-]",
            "relative error [-]",
        );
        c.log_x = true;
        let ns = [2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0];
        c.series.push(Series::new(
            "linear elements",
            ns.iter().map(|&n| (n, 1.0 / (n * n))).collect(),
            Style::LineMarkers,
        ));
        c.series.push(Series::new(
            "quadratic elements",
            ns.iter().map(|&n| (n, 0.3 / (n * n * n))).collect(),
            Style::LineMarkers,
        ));
        c.series.push(Series::new(
            "bad point skipped",
            vec![(0.0, 0.1), (-1.0, 0.2), (3.0, 0.15), (300.0, 0.15)],
            Style::Dashed,
        ));
        let p = tmp("log_x.png");
        write_png(&p, &c).unwrap();
        assert_png(&p);
    }

    #[test]
    fn report_tick_labels_of_tiny_values_keep_their_exponent() {
        assert_eq!(fmt_tick(1e-16, 1e-16, true), "1e-16");
        assert_eq!(fmt_tick(2.5e-17, 2.5e-17, true), "2.5e-17");
        assert_eq!(fmt_tick(0.25, 1.0, false), "0.25");
    }

    #[test]
    fn report_png_log_log() {
        let mut c = Chart::new("Cost", "free dofs", "time [s]");
        (c.log_x, c.log_y) = (true, true);
        let ns = [1e3, 1e4, 1e5, 1e6];
        c.series.push(Series::new(
            "n^1.5",
            ns.iter().map(|&n: &f64| (n, 1e-6 * n.powf(1.5))).collect(),
            Style::LineMarkers,
        ));
        c.series.push(Series::new(
            "dashed, one point skipped (y = 0)",
            vec![(1e3, 1e-3), (1e4, 0.0), (1e5, 1e-1), (1e6, 1.0)],
            Style::Dashed,
        ));
        let p = tmp("log_log.png");
        write_png(&p, &c).unwrap();
        assert_png(&p);
        // the runs a log y axis draws: y ≤ 0 breaks the line
        assert_eq!(drawable_runs(&c.series[1], (true, true)).len(), 2);
    }

    #[test]
    fn report_png_equal_aspect() {
        let mut c = Chart::new("Deformed meridian", "r [mm]", "z [mm]");
        c.equal_aspect = true;
        let quarter: Vec<(f64, f64)> = (0..=30)
            .map(|i| {
                let t = i as f64 / 30.0 * std::f64::consts::FRAC_PI_2;
                (t.cos(), t.sin())
            })
            .collect();
        c.series
            .push(Series::new("undeformed", quarter.clone(), Style::Dashed));
        c.series.push(Series::new(
            "deformed",
            quarter.iter().map(|&(r, z)| (1.6 * r, 1.3 * z)).collect(),
            Style::Line,
        ));
        let p = tmp("equal_aspect.png");
        write_png(&p, &c).unwrap();
        assert_png(&p);
    }

    #[test]
    fn report_png_extreme_ticks() {
        let mut a = Chart::new("Large negative values", "time t [s]", "force F [N]");
        a.series.push(Series::new(
            "F(t)",
            (0..50)
                .map(|i| (i as f64 * 1e-4, -1.2e6 + 9.1e4 * i as f64))
                .collect(),
            Style::Line,
        ));
        let mut b = Chart::new(
            "Narrow log range",
            "stretch λ [-]",
            "strain energy W [J/m³]",
        );
        b.log_x = true;
        b.series.push(Series::new(
            "W(λ)",
            (0..30)
                .map(|i| (1.0 + 0.05 * i as f64, -1.25e-3 + 1e-4 * i as f64))
                .collect(),
            Style::Dashed,
        ));
        let p = tmp("extreme_ticks.png");
        write_png_grid(&p, &[a, b], 2).unwrap();
        assert_png(&p);
        assert!(write_png_grid(&p, &[], 1).is_err());
    }

    #[test]
    fn report_log_ticks() {
        let (bold, light) = log_ticks(1.7, 310.0);
        assert_eq!(bold, vec![2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0]);
        assert!(light.contains(&3.0) && light.contains(&300.0));
        let (bold, _) = log_ticks(1e-6, 1e3);
        assert_eq!(bold.len(), 10);
        let (bold, _) = log_ticks(1.0, 2.45);
        assert!(bold.len() >= 4, "{bold:?}");
    }

    #[test]
    fn report_dash_split() {
        let px = |p: &(f64, f64)| (p.0, p.1);
        let d = dash_split(&[(0.0, 0.0), (0.0, 40.0)], &px, (false, false), 10.0, 6.0);
        // dashes [0,10], [16,26], [32,40]
        assert_eq!(d.len(), 3);
        assert_eq!(d[1], vec![(0.0, 16.0), (0.0, 26.0)]);
        assert_eq!(d[2], vec![(0.0, 32.0), (0.0, 40.0)]);
    }

    #[test]
    fn report_equalize_scales() {
        let (x, y) = equalize((0.0, 1.0), (0.0, 1.0), (800, 400), (false, false));
        let sx = (x.1 - x.0) / 800.0;
        let sy = (y.1 - y.0) / 400.0;
        assert!((sx - sy).abs() < 1e-12);
        assert_eq!(y, (0.0, 1.0));
        assert_eq!(x, (-0.5, 1.5), "extended symmetrically");
        // a fixed lower end stays: extended upward only
        let (x, _) = equalize((0.0, 1.0), (0.0, 1.0), (800, 400), (true, false));
        assert_eq!(x, (0.0, 2.0));
    }

    #[test]
    fn report_tick_format() {
        assert_eq!(fmt_tick(0.5, 4.0, false), "0.5");
        assert_eq!(fmt_tick(2.0, 4.0, false), "2");
        assert_eq!(fmt_tick(1e-17, 4.0, false), "0");
        assert_eq!(fmt_tick(0.30000000000000004, 1.0, false), "0.3");
        assert_eq!(fmt_tick(2e-4, 2e-3, true), "2e-4");
        assert_eq!(fmt_tick(1.5e-3, 2e-3, true), "1.5e-3");
        assert_eq!(fmt_tick(1e6, 1e6, true), "1e6");
        assert_eq!(fmt_tick(0.01, 0.01, false), "0.01");
        assert!(axis_sci(-1e6, 3e6) && axis_sci(0.0, 2e-3) && !axis_sci(-0.5, 4.0));
    }
}
