//! Hand-written plots: the grip success region as SVG, and a small line plot
//! as SVG or PNG (the paper's Figure 18 failure curve).
//!
//! No plotting crate: the pictures are a few dozen rectangles and lines, and
//! writing them directly keeps the output stable byte for byte, which makes
//! it easy to test and to diff.

use std::fmt::Write as _;

use crate::sim::region::Region;

mod font;
mod raster;

use raster::{Anchor, Canvas};

/// Why a plot could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The PNG encoder refused the image (it writes into memory, so this
    /// means an invalid image description, not an IO failure).
    #[error("cannot encode the plot as PNG: {0}")]
    Png(#[from] png::EncodingError),
}

/// The success box the paper reports for the right hand: 15..23 cm,
/// 0..-25 deg (section 5.5).
pub const PAPER_BOX: PaperBox = PaperBox {
    distance_min_cm: 15.0,
    distance_max_cm: 23.0,
    angle_min_deg: -25.0,
    angle_max_deg: 0.0,
};

/// A rectangle in (distance, angle) space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperBox {
    /// Nearest distance (cm).
    pub distance_min_cm: f64,
    /// Farthest distance (cm).
    pub distance_max_cm: f64,
    /// Lowest angle (deg).
    pub angle_min_deg: f64,
    /// Highest angle (deg).
    pub angle_max_deg: f64,
}

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 540.0;
const MARGIN_LEFT: f64 = 70.0;
const MARGIN_RIGHT: f64 = 150.0;
const MARGIN_TOP: f64 = 40.0;
const MARGIN_BOTTOM: f64 = 60.0;
const SUCCESS_FILL: &str = "#3aa655";
const PAPER_STROKE: &str = "#c0392b";
const REGION_TITLE: &str = "Right-hand grip success region (simulated NAO H25 V5)";
const REGION_X_LABEL: &str = "distance to the table (cm)";
const REGION_Y_LABEL: &str = "head-yaw angle to the cup (deg)";
const FAILURE_FILL: &str = "#d0d0d0";

/// The success region as an SVG document: distance (cm) on the horizontal
/// axis, head-yaw angle (deg) on the vertical axis, successful cells green,
/// failed cells grey, the paper's box as a dashed outline, with axis labels
/// and a legend.
pub fn region_svg(region: &Region) -> String {
    let frame = Frame::new(
        bounds(&region.distances_cm, region.grid.distance_step_cm),
        bounds(&region.angles_deg, region.grid.angle_step_deg),
    );
    let mut svg = String::new();
    open_document(
        &mut svg,
        "Right-hand grip success region (simulated NAO H25 V5)",
    );
    let cell_width = frame.scale_x(region.grid.distance_step_cm);
    let cell_height = frame.scale_y(region.grid.angle_step_deg);
    let _ = writeln!(svg, r##"<g id="cells" stroke="none">"##);
    for (angle, row) in region.angles_deg.iter().zip(&region.success) {
        for (distance, ok) in region.distances_cm.iter().zip(row) {
            let x = frame.x(*distance - 0.5 * region.grid.distance_step_cm);
            let y = frame.y(*angle + 0.5 * region.grid.angle_step_deg);
            let fill = if *ok { SUCCESS_FILL } else { FAILURE_FILL };
            let class = if *ok { "success" } else { "failure" };
            let _ = writeln!(
                svg,
                r##"<rect class="{class}" x="{x:.2}" y="{y:.2}" width="{cell_width:.2}" height="{cell_height:.2}" fill="{fill}"/>"##
            );
        }
    }
    let _ = writeln!(svg, "</g>");
    let paper = PAPER_BOX;
    let _ = writeln!(
        svg,
        r##"<rect id="paper-box" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="#c0392b" stroke-width="2" stroke-dasharray="8 5"/>"##,
        frame.x(paper.distance_min_cm),
        frame.y(paper.angle_max_deg),
        frame.scale_x(paper.distance_max_cm - paper.distance_min_cm),
        frame.scale_y(paper.angle_max_deg - paper.angle_min_deg),
    );
    draw_axes(
        &mut svg,
        &frame,
        "distance to the table (cm)",
        "head-yaw angle to the cup (deg)",
    );
    let legend_x = WIDTH - MARGIN_RIGHT + 15.0;
    let entries = [
        (SUCCESS_FILL, "grip succeeds"),
        (FAILURE_FILL, "grip fails"),
    ];
    for (index, (fill, label)) in entries.iter().enumerate() {
        let y = MARGIN_TOP + 10.0 + 24.0 * index as f64;
        let _ = writeln!(
            svg,
            r##"<rect x="{legend_x:.1}" y="{y:.1}" width="14" height="14" fill="{fill}"/><text x="{:.1}" y="{:.1}" font-size="12">{label}</text>"##,
            legend_x + 20.0,
            y + 12.0
        );
    }
    let y = MARGIN_TOP + 10.0 + 48.0;
    let _ = writeln!(
        svg,
        r##"<line x1="{legend_x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#c0392b" stroke-width="2" stroke-dasharray="8 5"/><text x="{:.1}" y="{:.1}" font-size="12">paper: 15-23 cm,</text><text x="{:.1}" y="{:.1}" font-size="12">0 to -25 deg</text>"##,
        y + 7.0,
        legend_x + 14.0,
        y + 7.0,
        legend_x + 20.0,
        y + 12.0,
        legend_x + 20.0,
        y + 27.0
    );
    svg.push_str("</svg>\n");
    svg
}

/// One named series of (x, y) points.
pub type Series = (String, Vec<(f64, f64)>);

const SERIES_COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
];

/// A line plot as an SVG document, one polyline per series, with axes,
/// ticks, labels and a legend.
pub fn line_plot_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let frame = Frame::new(series_bounds(series, 0), series_bounds(series, 1));
    let mut svg = String::new();
    open_document(&mut svg, title);
    for (index, (name, points)) in series.iter().enumerate() {
        let colour = SERIES_COLOURS[index % SERIES_COLOURS.len()];
        let path: Vec<String> = points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| format!("{:.2},{:.2}", frame.x(*x), frame.y(*y)))
            .collect();
        let _ = writeln!(
            svg,
            r##"<polyline class="series" fill="none" stroke="{colour}" stroke-width="2" points="{}"/>"##,
            path.join(" ")
        );
        let legend_x = WIDTH - MARGIN_RIGHT + 15.0;
        let y = MARGIN_TOP + 10.0 + 22.0 * index as f64;
        let _ = writeln!(
            svg,
            r##"<line x1="{legend_x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="12">{}</text>"##,
            legend_x + 18.0,
            legend_x + 24.0,
            y + 4.0,
            escape(name)
        );
    }
    draw_axes(&mut svg, &frame, x_label, y_label);
    svg.push_str("</svg>\n");
    svg
}

/// The same line plot rasterised into an RGB image and encoded as PNG:
/// axes, grid, ticks with their values, the series, a legend, the title and
/// the axis labels (in a built-in 5x7 bitmap font, upper case).
pub fn line_plot_png(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<Vec<u8>, PlotError> {
    let frame = Frame::new(series_bounds(series, 0), series_bounds(series, 1));
    let mut canvas = Canvas::new(WIDTH as usize, HEIGHT as usize);
    raster_axes(&mut canvas, &frame, title, x_label, y_label);
    for (index, (name, points)) in series.iter().enumerate() {
        let colour = hex_colour(SERIES_COLOURS[index % SERIES_COLOURS.len()]);
        let finite: Vec<&(f64, f64)> = points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        for pair in finite.windows(2) {
            let (x0, y0) = *pair[0];
            let (x1, y1) = *pair[1];
            canvas.thick_line(frame.x(x0), frame.y(y0), frame.x(x1), frame.y(y1), colour);
        }
        let legend_y = MARGIN_TOP + 10.0 + 22.0 * index as f64;
        let legend_x = WIDTH - MARGIN_RIGHT + 15.0;
        canvas.thick_line(legend_x, legend_y, legend_x + 18.0, legend_y, colour);
        canvas.text(legend_x + 24.0, legend_y, name, 1, Anchor::Start, BLACK);
    }
    Ok(canvas.encode_png(title, &format!("x: {x_label}; y: {y_label}"))?)
}

/// The success region as a PNG, the raster twin of [`region_svg`].
pub fn region_png(region: &Region) -> Result<Vec<u8>, PlotError> {
    let frame = Frame::new(
        bounds(&region.distances_cm, region.grid.distance_step_cm),
        bounds(&region.angles_deg, region.grid.angle_step_deg),
    );
    let mut canvas = Canvas::new(WIDTH as usize, HEIGHT as usize);
    let cell_width = frame.scale_x(region.grid.distance_step_cm);
    let cell_height = frame.scale_y(region.grid.angle_step_deg);
    for (angle, row) in region.angles_deg.iter().zip(&region.success) {
        for (distance, ok) in region.distances_cm.iter().zip(row) {
            let x = frame.x(*distance - 0.5 * region.grid.distance_step_cm);
            let y = frame.y(*angle + 0.5 * region.grid.angle_step_deg);
            let fill = hex_colour(if *ok { SUCCESS_FILL } else { FAILURE_FILL });
            canvas.fill_rect(x, y, cell_width, cell_height, fill);
        }
    }
    let paper = PAPER_BOX;
    canvas.dashed_rect(
        frame.x(paper.distance_min_cm),
        frame.y(paper.angle_max_deg),
        frame.scale_x(paper.distance_max_cm - paper.distance_min_cm),
        frame.scale_y(paper.angle_max_deg - paper.angle_min_deg),
        hex_colour(PAPER_STROKE),
    );
    raster_axes(
        &mut canvas,
        &frame,
        REGION_TITLE,
        REGION_X_LABEL,
        REGION_Y_LABEL,
    );
    let legend_x = WIDTH - MARGIN_RIGHT + 15.0;
    let entries = [
        (SUCCESS_FILL, "grip succeeds"),
        (FAILURE_FILL, "grip fails"),
    ];
    for (index, (fill, label)) in entries.iter().enumerate() {
        let y = MARGIN_TOP + 10.0 + 24.0 * index as f64;
        canvas.fill_rect(legend_x, y, 14.0, 14.0, hex_colour(fill));
        canvas.text(legend_x + 20.0, y + 7.0, label, 1, Anchor::Start, BLACK);
    }
    let y = MARGIN_TOP + 10.0 + 48.0;
    canvas.dashed_rect(legend_x, y, 14.0, 14.0, hex_colour(PAPER_STROKE));
    canvas.text(
        legend_x + 20.0,
        y + 7.0,
        "paper box",
        1,
        Anchor::Start,
        BLACK,
    );
    Ok(canvas.encode_png(REGION_TITLE, "success region")?)
}

const BLACK: [u8; 3] = [0, 0, 0];

/// Axes, grid lines, ticks with values, title and axis labels.
fn raster_axes(canvas: &mut Canvas, frame: &Frame, title: &str, x_label: &str, y_label: &str) {
    let left = MARGIN_LEFT;
    let right = WIDTH - MARGIN_RIGHT;
    let top = MARGIN_TOP;
    let bottom = HEIGHT - MARGIN_BOTTOM;
    let light = [225, 225, 225];
    for tick in ticks(frame.x_min, frame.x_max) {
        let x = frame.x(tick);
        canvas.line(x, top, x, bottom, light);
        canvas.line(x, bottom, x, bottom + 6.0, BLACK);
        canvas.text(
            x,
            bottom + 16.0,
            &format_tick(tick),
            1,
            Anchor::Middle,
            BLACK,
        );
    }
    for tick in ticks(frame.y_min, frame.y_max) {
        let y = frame.y(tick);
        canvas.line(left, y, right, y, light);
        canvas.line(left - 6.0, y, left, y, BLACK);
        canvas.text(left - 9.0, y, &format_tick(tick), 1, Anchor::End, BLACK);
    }
    canvas.line(left, bottom, right, bottom, BLACK);
    canvas.line(left, top, left, bottom, BLACK);
    let middle = left + 0.5 * Frame::plot_width();
    // Double size when the title fits, else the plain font.
    let double_width = (title.chars().count() * 12) as f64;
    let title_scale = if double_width <= WIDTH - 20.0 { 2 } else { 1 };
    let title_x = if title_scale == 2 {
        middle.clamp(10.0 + 0.5 * double_width, WIDTH - 10.0 - 0.5 * double_width)
    } else {
        middle
    };
    canvas.text(title_x, 20.0, title, title_scale, Anchor::Middle, BLACK);
    canvas.text(middle, HEIGHT - 18.0, x_label, 1, Anchor::Middle, BLACK);
    canvas.vertical_text(18.0, top + 0.5 * Frame::plot_height(), y_label, 1, BLACK);
}

/// Data ranges mapped onto the plotting area.
struct Frame {
    x_min: f64,
    x_max: f64,
    y_min: f64,
    y_max: f64,
}

impl Frame {
    fn new((x_min, x_max): (f64, f64), (y_min, y_max): (f64, f64)) -> Frame {
        Frame {
            x_min,
            x_max,
            y_min,
            y_max,
        }
    }

    fn plot_width() -> f64 {
        WIDTH - MARGIN_LEFT - MARGIN_RIGHT
    }

    fn plot_height() -> f64 {
        HEIGHT - MARGIN_TOP - MARGIN_BOTTOM
    }

    fn scale_x(&self, dx: f64) -> f64 {
        dx / (self.x_max - self.x_min) * Frame::plot_width()
    }

    fn scale_y(&self, dy: f64) -> f64 {
        dy / (self.y_max - self.y_min) * Frame::plot_height()
    }

    fn x(&self, value: f64) -> f64 {
        MARGIN_LEFT + self.scale_x(value - self.x_min)
    }

    fn y(&self, value: f64) -> f64 {
        HEIGHT - MARGIN_BOTTOM - self.scale_y(value - self.y_min)
    }
}

/// Range covered by grid cells centred on `values`, never empty.
fn bounds(values: &[f64], step: f64) -> (f64, f64) {
    let min = values.first().copied().unwrap_or(0.0) - 0.5 * step;
    let max = values.last().copied().unwrap_or(1.0) + 0.5 * step;
    widen(min, max)
}

fn series_bounds(series: &[Series], coordinate: usize) -> (f64, f64) {
    let values = series
        .iter()
        .flat_map(|(_, points)| points.iter())
        .map(|point| if coordinate == 0 { point.0 } else { point.1 })
        .filter(|value| value.is_finite());
    let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if min > max {
        return (0.0, 1.0);
    }
    // Failure counts start at zero; keep zero on the axis when close.
    let min = if min > 0.0 && min < 0.5 * max {
        0.0
    } else {
        min
    };
    widen(min, max)
}

fn widen(min: f64, max: f64) -> (f64, f64) {
    if max - min < 1e-9 {
        (min - 0.5, max + 0.5)
    } else {
        (min, max)
    }
}

/// Round tick positions, about five per axis.
fn ticks(min: f64, max: f64) -> Vec<f64> {
    let span = max - min;
    let raw = span / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|step| *step >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (min / step).ceil() * step;
    let n_ticks = ((max - first) / step + 1e-9).floor() as usize + 1;
    (0..n_ticks.min(50))
        .map(|i| first + i as f64 * step)
        .collect()
}

fn format_tick(value: f64) -> String {
    if (value - value.round()).abs() < 1e-9 {
        format!("{}", value.round() as i64)
    } else {
        format!("{value:.1}")
    }
}

fn open_document(svg: &mut String, title: &str) {
    let _ = writeln!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif">"##
    );
    let _ = writeln!(svg, "<title>{}</title>", escape(title));
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let _ = writeln!(
        svg,
        r##"<text x="{:.1}" y="24" font-size="15" text-anchor="middle">{}</text>"##,
        MARGIN_LEFT + 0.5 * Frame::plot_width(),
        escape(title)
    );
}

fn draw_axes(svg: &mut String, frame: &Frame, x_label: &str, y_label: &str) {
    let left = MARGIN_LEFT;
    let right = WIDTH - MARGIN_RIGHT;
    let top = MARGIN_TOP;
    let bottom = HEIGHT - MARGIN_BOTTOM;
    let _ = writeln!(svg, r##"<g id="axes" stroke="black" font-size="11">"##);
    let _ = writeln!(
        svg,
        r##"<line x1="{left}" y1="{bottom}" x2="{right}" y2="{bottom}"/><line x1="{left}" y1="{top}" x2="{left}" y2="{bottom}"/>"##
    );
    for tick in ticks(frame.x_min, frame.x_max) {
        let x = frame.x(tick);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.2}" y1="{bottom}" x2="{x:.2}" y2="{:.1}"/><text x="{x:.2}" y="{:.1}" stroke="none" text-anchor="middle">{}</text>"##,
            bottom + 6.0,
            bottom + 20.0,
            format_tick(tick)
        );
    }
    for tick in ticks(frame.y_min, frame.y_max) {
        let y = frame.y(tick);
        let _ = writeln!(
            svg,
            r##"<line x1="{:.1}" y1="{y:.2}" x2="{left}" y2="{y:.2}"/><text x="{:.1}" y="{:.2}" stroke="none" text-anchor="end">{}</text>"##,
            left - 6.0,
            left - 9.0,
            y + 4.0,
            format_tick(tick)
        );
    }
    let _ = writeln!(svg, "</g>");
    let _ = writeln!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text>"##,
        left + 0.5 * Frame::plot_width(),
        HEIGHT - 15.0,
        escape(x_label)
    );
    let y_mid = top + 0.5 * Frame::plot_height();
    let _ = writeln!(
        svg,
        r##"<text x="18" y="{y_mid:.1}" font-size="13" text-anchor="middle" transform="rotate(-90 18 {y_mid:.1})">{}</text>"##,
        escape(y_label)
    );
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn hex_colour(hex: &str) -> [u8; 3] {
    let channel = |range: std::ops::Range<usize>| {
        hex.get(range)
            .and_then(|digits| u8::from_str_radix(digits, 16).ok())
            .unwrap_or(0)
    };
    [channel(1..3), channel(3..5), channel(5..7)]
}
