//! Figures, drawn with `plotters`: the grip success region, and line plots
//! such as the paper's Figure 18 (failures over the episodes of each pass),
//! each as SVG or PNG.
//!
//! One drawing function per figure, generic over plotters' backend, so the
//! SVG and the PNG show the same picture. The PNG's text is rasterised from
//! a bundled subset of DejaVu Sans (`assets/fonts/`), so drawing needs no
//! system font; the SVG names the family `sans-serif` and leaves the glyphs
//! to the viewer.

use std::sync::Once;

use nao_exec::sim::region::Region;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Why a plot could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// plotters refused to draw (in memory, so a font or layout problem,
    /// not an IO failure).
    #[error("cannot draw the plot: {0}")]
    Draw(String),
    /// The PNG encoder refused the image (it writes into memory, so this
    /// means an invalid image description, not an IO failure).
    #[error("cannot encode the plot as PNG: {0}")]
    Png(#[from] png::EncodingError),
}

/// The success box the paper reports for the right hand: 15..23 cm,
/// 0..-25 deg (section 5.5).
pub(crate) const PAPER_BOX: PaperBox = PaperBox {
    distance_min_cm: 15.0,
    distance_max_cm: 23.0,
    angle_min_deg: -25.0,
    angle_max_deg: 0.0,
};

/// A rectangle in (distance, angle) space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PaperBox {
    /// Nearest distance (cm).
    pub distance_min_cm: f64,
    /// Farthest distance (cm).
    pub distance_max_cm: f64,
    /// Lowest angle (deg).
    pub angle_min_deg: f64,
    /// Highest angle (deg).
    pub angle_max_deg: f64,
}

/// One named series of (x, y) points.
pub(crate) type Series = (String, Vec<(f64, f64)>);

/// A line plot as an SVG document: one polyline per series (with a marker
/// every few points), axes with ticks and tick labels, axis labels, a title
/// and a legend placed where it hides no curve.
pub fn line_plot_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    svg(&Figure::Lines(LinePlot {
        title,
        x_label,
        y_label,
        series,
    }))
}

/// The same line plot as a PNG image of [`WIDTH`] x [`HEIGHT`] pixels.
pub fn line_plot_png(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<Vec<u8>, PlotError> {
    png(&Figure::Lines(LinePlot {
        title,
        x_label,
        y_label,
        series,
    }))
}

/// The success region as an SVG document: distance (cm) on the horizontal
/// axis, head-yaw angle (deg) on the vertical axis, successful cells green,
/// failed cells grey, the paper's box as a dashed outline, with axis labels
/// and a legend beside the plot.
pub fn region_svg(region: &Region) -> String {
    svg(&Figure::Region(region))
}

/// The success region as a PNG, the raster twin of [`region_svg`].
pub fn region_png(region: &Region) -> Result<Vec<u8>, PlotError> {
    png(&Figure::Region(region))
}

/// Width of every figure, in pixels (SVG user units).
pub const WIDTH: u32 = 720;
/// Height of every figure, in pixels (SVG user units).
pub(crate) const HEIGHT: u32 = 540;

const FONT: &str = "sans-serif";
const FONT_DATA: &[u8] = include_bytes!("../assets/fonts/DejaVuSans-subset.ttf");
// Sizes in plotters' units (the SVG's font-size is these over 1.24).
const TITLE_SIZE: f64 = 21.0;
const AXIS_LABEL_SIZE: f64 = 17.0;
const TICK_LABEL_SIZE: f64 = 14.0;
const LEGEND_SIZE: f64 = 15.0;

// matplotlib's first colours: told apart by most colour-blind readers, and
// the markers tell the curves apart in grey print.
const SERIES_COLOURS: [RGBColor; 6] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
];
const GRID: RGBColor = RGBColor(0xe0, 0xe0, 0xe0);
const SUCCESS_FILL: RGBColor = RGBColor(0x3a, 0xa6, 0x55);
const FAILURE_FILL: RGBColor = RGBColor(0xd0, 0xd0, 0xd0);
const PAPER_STROKE: RGBColor = RGBColor(0xc0, 0x39, 0x2b);
const REGION_TITLE: &str = "Right-hand grip success region (simulated NAO H25 V5)";
const REGION_X_LABEL: &str = "distance to the table (cm)";
const REGION_Y_LABEL: &str = "head-yaw angle to the cup (deg)";
/// Markers per series at most, so a long run is not a solid bead chain.
const MAX_MARKERS: usize = 12;

#[cfg(test)]
mod tests;

type DrawError<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;
type DrawResult<DB> = Result<(), DrawError<DB>>;

/// What to draw; the same value is drawn by either backend.
enum Figure<'a> {
    Lines(LinePlot<'a>),
    Region(&'a Region),
}

struct LinePlot<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series],
}

impl Figure<'_> {
    fn title(&self) -> &str {
        match self {
            Figure::Lines(plot) => plot.title,
            Figure::Region(_) => REGION_TITLE,
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        register_font();
        root.fill(&WHITE)?;
        let body = root
            .margin(8, 0, 0, 0)
            .titled(self.title(), (FONT, TITLE_SIZE))?;
        match self {
            Figure::Lines(plot) => draw_lines(root, &body, plot),
            Figure::Region(region) => draw_region(root, &body, region),
        }
    }
}

fn svg(figure: &Figure) -> String {
    let mut svg = String::new();
    let outcome = {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        figure.draw(&root).and_then(|()| root.present())
    };
    // The backend writes into a string and the font is built in, so this
    // does not happen; if it did, the document stays well formed and says
    // why it is incomplete instead of the program stopping.
    if let Err(err) = outcome {
        svg.push_str(&format!(
            "<!-- drawing stopped: {} -->\n",
            escape(&err.to_string()).replace("--", "- -")
        ));
    }
    // plotters writes no <title>; viewers show it as the document's name.
    if let Some(end) = svg.find(">\n") {
        svg.insert_str(
            end + 2,
            &format!("<title>{}</title>\n", escape(figure.title())),
        );
    }
    svg
}

fn png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let mut pixels = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present())
            .map_err(|err| PlotError::Draw(err.to_string()))?;
    }
    let mut res = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut res, WIDTH, HEIGHT);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.add_text_chunk("Title".to_string(), figure.title().to_string())?;
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&pixels)?;
    }
    Ok(res)
}

/// The bundled font under the family name every figure asks for. plotters
/// keeps one process-wide table, so this runs once.
fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // A bundled font that fails to parse shows as a draw error
        // (`FontUnavailable`) on the first text, which the tests would see.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_DATA);
    });
}

/// `root` is the whole image (its coordinates are pixels), `area` the part
/// below the title.
fn draw_lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    plot: &LinePlot,
) -> DrawResult<DB> {
    let series: Vec<(&str, Vec<(f64, f64)>)> = plot
        .series
        .iter()
        .map(|(name, points)| {
            let finite = points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            (name.as_str(), finite)
        })
        .collect();
    let x_range = data_range(
        series
            .iter()
            .flat_map(|(_, points)| points.iter().map(|p| p.0)),
    );
    let y_range = data_range(
        series
            .iter()
            .flat_map(|(_, points)| points.iter().map(|p| p.1)),
    );
    // Counts start at zero: keep zero on the axis when the data come close,
    // and leave a little room above the highest point.
    let y_min = if y_range.0 > 0.0 && y_range.0 < 0.5 * y_range.1 {
        0.0
    } else {
        y_range.0
    };
    let y_range = (y_min, y_range.1 + 0.04 * (y_range.1 - y_min));
    let entries: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .map(|(index, (name, _))| LegendEntry {
            label: name.to_string(),
            swatch: Swatch::Line(index),
        })
        .collect();
    let legend = Legend::measure(area, entries)?;

    let (mut chart, corner) = place_legend(area, &legend, &series, x_range, y_range)?;
    let integral = series
        .iter()
        .flat_map(|(_, points)| points.iter())
        .all(|(x, y)| x.fract() == 0.0 && y.fract() == 0.0);
    let x_labels = tick_count(x_range, integral);
    let y_labels = tick_count(y_range, integral);
    chart
        .configure_mesh()
        .x_desc(plot.x_label)
        .y_desc(plot.y_label)
        .x_labels(x_labels)
        .y_labels(y_labels)
        .x_label_formatter(&|value| format_tick(*value))
        .y_label_formatter(&|value| format_tick(*value))
        .axis_desc_style((FONT, AXIS_LABEL_SIZE))
        .label_style((FONT, TICK_LABEL_SIZE))
        .bold_line_style(GRID)
        .max_light_lines(0)
        .axis_style(BLACK)
        .draw()?;
    for (index, (_, points)) in series.iter().enumerate() {
        let colour = series_colour(index);
        chart.draw_series(LineSeries::new(
            points.iter().copied(),
            colour.stroke_width(2),
        ))?;
        let every = points.len().div_ceil(MAX_MARKERS).max(1);
        // Spread the series' markers over the stride, so two curves that
        // run together still show both markers.
        let shift = (index * every).div_ceil(series.len()) % every;
        let marked = points
            .iter()
            .enumerate()
            .filter(|(position, _)| position % every == shift)
            .map(|(_, point)| *point);
        for point in marked {
            Marker::for_series(index).draw(root, chart.backend_coord(&point), colour)?;
        }
    }
    draw_frame(root, &chart)?;
    if let Some(corner) = corner {
        let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
        let origin = corner.origin(&x_pixels, &y_pixels, &legend);
        legend.draw(root, origin)?;
    }
    Ok(())
}

fn draw_region<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    region: &Region,
) -> DrawResult<DB> {
    let step_x = region.grid.distance_step_cm;
    let step_y = region.grid.angle_step_deg;
    let x_range = cell_range(&region.distances_cm, step_x);
    let y_range = cell_range(&region.angles_deg, step_y);
    let paper = PAPER_BOX;
    let legend = Legend::measure(
        area,
        vec![
            LegendEntry {
                label: "grip succeeds".to_string(),
                swatch: Swatch::Fill(SUCCESS_FILL),
            },
            LegendEntry {
                label: "grip fails".to_string(),
                swatch: Swatch::Fill(FAILURE_FILL),
            },
            LegendEntry {
                label: "paper's box".to_string(),
                swatch: Swatch::Dashed(PAPER_STROKE),
            },
        ],
    )?;
    // The cells fill the plot, so the legend stands to its right.
    let right = legend.width as i32 + 2 * LEGEND_INSET + 5;
    let mut chart = build_chart(area, x_range, y_range, right)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(REGION_X_LABEL)
        .y_desc(REGION_Y_LABEL)
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&|value| format_tick(*value))
        .y_label_formatter(&|value| format_tick(*value))
        .axis_desc_style((FONT, AXIS_LABEL_SIZE))
        .label_style((FONT, TICK_LABEL_SIZE))
        .axis_style(BLACK)
        .draw()?;
    let plot = chart.plotting_area();
    for (angle, row) in region.angles_deg.iter().zip(&region.success) {
        for (distance, ok) in region.distances_cm.iter().zip(row) {
            let fill = if *ok { SUCCESS_FILL } else { FAILURE_FILL };
            plot.draw(&Rectangle::new(
                [
                    (distance - 0.5 * step_x, angle + 0.5 * step_y),
                    (distance + 0.5 * step_x, angle - 0.5 * step_y),
                ],
                fill.filled(),
            ))?;
        }
    }
    let corners = [
        (paper.distance_min_cm, paper.angle_max_deg),
        (paper.distance_max_cm, paper.angle_max_deg),
        (paper.distance_max_cm, paper.angle_min_deg),
        (paper.distance_min_cm, paper.angle_min_deg),
        (paper.distance_min_cm, paper.angle_max_deg),
    ];
    plot.draw(&DashedPathElement::new(
        corners,
        8,
        5,
        PAPER_STROKE.stroke_width(2),
    ))?;
    draw_frame(root, &chart)?;
    let (x_pixels, y_pixels) = plot.get_pixel_range();
    legend.draw(root, (x_pixels.end + LEGEND_INSET, y_pixels.start))?;
    Ok(())
}

/// The chart of a line plot and the corner its legend goes in: the first
/// corner where it hides no curve; when every corner would, the top of the
/// axis is raised until the band above the highest point holds it (upper
/// left). No corner for an empty legend.
fn place_legend<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    legend: &Legend,
    series: &[(&str, Vec<(f64, f64)>)],
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<(Chart<'a, DB>, Option<Corner>), DrawError<DB>> {
    let chart = build_chart(area, x_range, y_range, LINE_PLOT_RIGHT_MARGIN)?;
    if legend.entries.is_empty() {
        return Ok((chart, None));
    }
    if let Some(corner) = legend.free_corner(&chart, series) {
        return Ok((chart, Some(corner)));
    }
    let (_, pixels) = chart.plotting_area().get_pixel_range();
    let plot_height = f64::from(pixels.end - pixels.start);
    let band = f64::from(legend.height) + f64::from(2 * LEGEND_INSET + LEGEND_CLEARANCE);
    let share = (band / plot_height).min(0.9);
    let (y_min, y_max) = y_range;
    let top = (y_max - share * y_min) / (1.0 - share);
    let chart = build_chart(area, x_range, (y_min, top), LINE_PLOT_RIGHT_MARGIN)?;
    Ok((chart, Some(Corner::UpperLeft)))
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn build_chart<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x_min, x_max): (f64, f64),
    (y_min, y_max): (f64, f64),
    right_margin: i32,
) -> Result<Chart<'a, DB>, DrawError<DB>> {
    ChartBuilder::on(area)
        .margin_top(10)
        .margin_left(10)
        .margin_bottom(10)
        .margin_right(right_margin)
        .x_label_area_size(52)
        .y_label_area_size(62)
        .build_cartesian_2d(x_min..x_max, y_min..y_max)
}

/// A box around the plot, as paper figures have, over the cells' edges.
fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
) -> DrawResult<DB> {
    let (x, y) = chart.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [(x.start, y.start), (x.end - 1, y.end - 1)],
        BLACK.stroke_width(1),
    ))
}

const LEGEND_INSET: i32 = 10;
const LEGEND_PADDING: i32 = 8;
const LEGEND_SWATCH: i32 = 30;
const LEGEND_GAP: i32 = 8;
/// Pixels kept free between a legend and the nearest curve.
const LEGEND_CLEARANCE: i32 = 6;
/// Room right of a line plot for the last tick label.
const LINE_PLOT_RIGHT_MARGIN: i32 = 25;

/// A legend: a framed box of swatches and labels, measured before it is
/// placed so the line plot can find a corner it does not hide a curve in.
struct Legend {
    entries: Vec<LegendEntry>,
    row_height: i32,
    width: u32,
    height: u32,
}

struct LegendEntry {
    label: String,
    swatch: Swatch,
}

enum Swatch {
    /// The line and marker of series `n`.
    Line(usize),
    Fill(RGBColor),
    Dashed(RGBColor),
}

impl Legend {
    fn measure<DB: DrawingBackend>(
        area: &DrawingArea<DB, Shift>,
        entries: Vec<LegendEntry>,
    ) -> Result<Legend, DrawError<DB>> {
        let style: TextStyle = (FONT, LEGEND_SIZE).into();
        let mut label_width = 0;
        let mut row_height = 0;
        for entry in &entries {
            let (width, height) = area.estimate_text_size(&entry.label, &style)?;
            label_width = label_width.max(width);
            row_height = row_height.max(height as i32 + 6);
        }
        let rows = entries.len() as i32;
        Ok(Legend {
            entries,
            row_height,
            width: (2 * LEGEND_PADDING + LEGEND_SWATCH + LEGEND_GAP) as u32 + label_width,
            height: (2 * LEGEND_PADDING + rows * row_height) as u32,
        })
    }

    /// The first corner (upper left, upper right, lower right, lower left)
    /// where the legend covers no point of any curve; `None` when each does.
    fn free_corner<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        series: &[(&str, Vec<(f64, f64)>)],
    ) -> Option<Corner> {
        let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
        let pixels: Vec<(i32, i32)> = series
            .iter()
            .flat_map(|(_, points)| {
                let ends: Vec<(i32, i32)> = points.iter().map(|p| chart.backend_coord(p)).collect();
                let mut dense = ends.first().copied().into_iter().collect::<Vec<_>>();
                for pair in ends.windows(2) {
                    dense.extend(along(pair[0], pair[1]));
                }
                dense
            })
            .collect();
        [
            Corner::UpperLeft,
            Corner::UpperRight,
            Corner::LowerRight,
            Corner::LowerLeft,
        ]
        .into_iter()
        .find(|corner| {
            let (x0, y0) = corner.origin(&x_pixels, &y_pixels, self);
            let (x1, y1) = (x0 + self.width as i32, y0 + self.height as i32);
            let clear = LEGEND_CLEARANCE;
            !pixels.iter().any(|(x, y)| {
                (x0 - clear..=x1 + clear).contains(x) && (y0 - clear..=y1 + clear).contains(y)
            })
        })
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (x, y): (i32, i32),
    ) -> DrawResult<DB> {
        if self.entries.is_empty() {
            return Ok(());
        }
        let (x1, y1) = (x + self.width as i32, y + self.height as i32);
        area.draw(&Rectangle::new([(x, y), (x1, y1)], WHITE.filled()))?;
        area.draw(&Rectangle::new(
            [(x, y), (x1, y1)],
            RGBColor(0x80, 0x80, 0x80).stroke_width(1),
        ))?;
        let style = TextStyle::from((FONT, LEGEND_SIZE)).pos(Pos::new(HPos::Left, VPos::Center));
        for (row, entry) in self.entries.iter().enumerate() {
            let middle = y + LEGEND_PADDING + row as i32 * self.row_height + self.row_height / 2;
            let left = x + LEGEND_PADDING;
            let right = left + LEGEND_SWATCH;
            match entry.swatch {
                Swatch::Line(index) => {
                    area.draw(&PathElement::new(
                        [(left, middle), (right, middle)],
                        series_colour(index).stroke_width(2),
                    ))?;
                    Marker::for_series(index).draw(
                        area,
                        ((left + right) / 2, middle),
                        series_colour(index),
                    )?;
                }
                Swatch::Fill(colour) => area.draw(&Rectangle::new(
                    [(left + 7, middle - 8), (right - 7, middle + 8)],
                    colour.filled(),
                ))?,
                Swatch::Dashed(colour) => area.draw(&DashedPathElement::new(
                    [(left, middle), (right, middle)],
                    8,
                    5,
                    colour.stroke_width(2),
                ))?,
            }
            area.draw(&Text::new(
                entry.label.clone(),
                (right + LEGEND_GAP, middle),
                style.clone(),
            ))?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Corner {
    UpperLeft,
    UpperRight,
    LowerRight,
    LowerLeft,
}

impl Corner {
    /// Top-left pixel of a legend in this corner of the plot.
    fn origin(
        self,
        x: &std::ops::Range<i32>,
        y: &std::ops::Range<i32>,
        legend: &Legend,
    ) -> (i32, i32) {
        let left = x.start + LEGEND_INSET;
        let right = x.end - LEGEND_INSET - legend.width as i32;
        let top = y.start + LEGEND_INSET;
        let bottom = y.end - LEGEND_INSET - legend.height as i32;
        match self {
            Corner::UpperLeft => (left, top),
            Corner::UpperRight => (right, top),
            Corner::LowerRight => (right, bottom),
            Corner::LowerLeft => (left, bottom),
        }
    }
}

/// Markers that tell series apart without colour.
#[derive(Debug, Clone, Copy)]
enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
}

impl Marker {
    fn for_series(index: usize) -> Marker {
        [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
        ][index % 4]
    }

    /// Draws the marker centred on pixel `(x, y)` of `root`.
    fn draw<DB: DrawingBackend>(
        self,
        root: &DrawingArea<DB, Shift>,
        (x, y): (i32, i32),
        colour: RGBColor,
    ) -> DrawResult<DB> {
        let style = colour.filled();
        match self {
            Marker::Circle => root.draw(&Circle::new((x, y), 4, style)),
            Marker::Square => root.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], style)),
            Marker::Triangle => root.draw(&TriangleMarker::new((x, y), 6, style)),
            Marker::Diamond => root.draw(&Polygon::new(
                vec![(x, y - 5), (x + 5, y), (x, y + 5), (x - 5, y)],
                style,
            )),
        }
    }
}

/// Pixels every 3 px from `from` (exclusive) to `to` (inclusive).
fn along(from: (i32, i32), to: (i32, i32)) -> impl Iterator<Item = (i32, i32)> {
    let (dx, dy) = (f64::from(to.0 - from.0), f64::from(to.1 - from.1));
    let steps = (dx.hypot(dy) / 3.0).ceil().max(1.0) as i32;
    (1..=steps).map(move |step| {
        let t = f64::from(step) / f64::from(steps);
        (
            from.0 + (t * dx).round() as i32,
            from.1 + (t * dy).round() as i32,
        )
    })
}

fn series_colour(index: usize) -> RGBColor {
    SERIES_COLOURS[index % SERIES_COLOURS.len()]
}

/// Smallest and largest value, never an empty range; (0, 1) for no values.
fn data_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if min > max {
        return (0.0, 1.0);
    }
    widen(min, max)
}

/// Range covered by grid cells centred on `values`, never empty.
fn cell_range(values: &[f64], step: f64) -> (f64, f64) {
    let min = values.first().copied().unwrap_or(0.0) - 0.5 * step;
    let max = values.last().copied().unwrap_or(1.0) + 0.5 * step;
    widen(min, max)
}

fn widen(min: f64, max: f64) -> (f64, f64) {
    if max - min < 1e-9 {
        (min - 0.5, max + 0.5)
    } else {
        (min, max)
    }
}

/// How many tick labels to ask plotters for: about eight, and no more than
/// one per unit when the data are counts, so no tick falls between two.
fn tick_count((min, max): (f64, f64), integral: bool) -> usize {
    if integral {
        ((max - min).floor() as usize + 1).clamp(2, 8)
    } else {
        8
    }
}

/// A tick value as a figure prints it: no trailing zeros, and a minus
/// sign (U+2212) rather than a hyphen before negative values.
fn format_tick(value: f64) -> String {
    let text = if (value - value.round()).abs() < 1e-9 {
        format!("{}", value.round() as i64)
    } else {
        format!("{value:.2}").trim_end_matches('0').to_string()
    };
    text.replace('-', "\u{2212}")
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
