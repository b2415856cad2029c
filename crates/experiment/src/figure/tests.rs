use super::*;
use nao_exec::sim::region::Grid;
use nao_exec::sim::NaoSim;

/// The three passes of the paper's procedure as `failure_curves` names
/// them, with cumulative failures like a noise-free run's.
fn three_passes() -> Vec<Series> {
    let curve = |failures: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..=20)
            .map(|episode| (episode as f64, failures(episode)))
            .collect()
    };
    vec![
        (
            "without ADKRA".to_string(),
            curve(&|episode| (episode / 2) as f64),
        ),
        (
            "with ADKRA (learning)".to_string(),
            curve(&|episode| episode.min(6) as f64 / 2.0),
        ),
        ("repeat (refined KB)".to_string(), curve(&|_| 0.0)),
    ]
}

fn small_grid() -> Grid {
    Grid {
        distance_min_cm: 12.0,
        distance_max_cm: 26.0,
        distance_step_cm: 2.0,
        angle_min_deg: -30.0,
        angle_max_deg: 10.0,
        angle_step_deg: 10.0,
    }
}

/// Width, height and RGB pixels of a PNG.
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("our own PNG decodes");
    let mut pixels = vec![0; reader.output_buffer_size().expect("size fits")];
    let info = reader.next_frame(&mut pixels).expect("one frame");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

fn count(pixels: &[u8], colour: RGBColor) -> usize {
    let RGBColor(r, g, b) = colour;
    pixels.chunks(3).filter(|pixel| *pixel == [r, g, b]).count()
}

fn series_polylines(svg: &str, RGBColor(r, g, b): RGBColor) -> usize {
    let stroke = format!(r##"stroke="#{r:02X}{g:02X}{b:02X}""##);
    svg.lines()
        .filter(|line| line.starts_with("<polyline") && line.contains(&stroke))
        .count()
}

/// The text of every `<text>` element, whitespace trimmed.
fn svg_texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|rest| {
            let body = &rest[rest.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim())
        })
        .collect()
}

#[test]
fn the_failure_figure_names_the_three_passes_both_axes_and_its_ticks() {
    let svg = line_plot_svg(
        "distance: failures over episodes",
        "episode",
        "failures so far",
        &three_passes(),
    );
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("<title>distance: failures over episodes</title>"));
    let texts = svg_texts(&svg);
    for expected in [
        "distance: failures over episodes",
        "episode",
        "failures so far",
        "without ADKRA",
        "with ADKRA (learning)",
        "repeat (refined KB)",
        // Tick labels at both ends of both axes: 0..20 episodes, 0..10 failures.
        "0",
        "20",
        "10",
    ] {
        assert!(texts.contains(&expected), "{expected:?} not in {texts:?}");
    }
    // The y axis is a count: no tick between two whole numbers.
    assert!(!texts.iter().any(|text| text.contains('.')), "{texts:?}");
    // The y label is turned to run up the axis.
    assert!(svg.contains("rotate(270"));
    // In its colour, one polyline for the curve, one for the legend swatch.
    for colour in &SERIES_COLOURS[..3] {
        assert_eq!(series_polylines(&svg, *colour), 2, "{colour:?}");
    }
    assert_eq!(series_polylines(&svg, SERIES_COLOURS[3]), 0);
    assert_balanced_tags(&svg);
}

#[test]
fn svg_text_is_escaped() {
    let series = vec![(
        "with ADKRA & co".to_string(),
        vec![(1.0, 0.4), (2.0, 0.2), (3.0, 0.0)],
    )];
    let svg = line_plot_svg("a < b", "episode", "failure rate", &series);
    assert!(svg.contains("with ADKRA &amp; co"));
    assert!(svg.contains("<title>a &lt; b</title>"));
    assert!(!svg.contains("a < b"));
    assert_balanced_tags(&svg);
}

#[test]
fn the_failure_figure_png_has_the_requested_size_the_curves_and_text() {
    let bytes = line_plot_png("Failures", "episode", "failures", &three_passes())
        .expect("drawing into memory cannot fail");
    let (width, height, pixels) = decode(&bytes);
    assert_eq!((width, height), (WIDTH, HEIGHT));
    for colour in &SERIES_COLOURS[..3] {
        assert!(count(&pixels, *colour) > 100, "{colour:?}");
    }
    assert_eq!(count(&pixels, SERIES_COLOURS[3]), 0, "only three series");
    // The title is drawn from the bundled font: dark pixels in its band.
    let title_band = &pixels[..(30 * WIDTH * 3) as usize];
    let dark = title_band
        .chunks(3)
        .filter(|pixel| pixel.iter().all(|channel| *channel < 100))
        .count();
    assert!(dark > 50, "{dark} dark pixels in the title band");
}

#[test]
fn an_empty_plot_still_has_its_axes_and_labels() {
    let svg = line_plot_svg("nothing yet", "episode", "failures", &[]);
    let texts = svg_texts(&svg);
    for expected in ["nothing yet", "episode", "failures", "0", "1"] {
        assert!(texts.contains(&expected), "{expected:?} not in {texts:?}");
    }
    assert!(SERIES_COLOURS
        .iter()
        .all(|colour| series_polylines(&svg, *colour) == 0));
    assert_balanced_tags(&svg);
    let (width, height, pixels) = decode(&line_plot_png("empty", "x", "y", &[]).expect("draws"));
    assert_eq!((width, height), (WIDTH, HEIGHT));
    assert!(count(&pixels, RGBColor(0, 0, 0)) > 1000, "axes and frame");
    // Points that are not finite are left out, not drawn at the origin.
    let series = vec![(
        "nan".to_string(),
        vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)],
    )];
    assert!(line_plot_png("nan", "x", "y", &series).is_ok());
}

#[test]
fn the_legend_goes_where_it_hides_no_curve() {
    // On axes from 0 to 10 both ways.
    let corner_for = |points: &[(f64, f64)]| {
        let mut buffer = vec![0; (WIDTH * HEIGHT * 3) as usize];
        let root = BitMapBackend::with_buffer(&mut buffer, (WIDTH, HEIGHT)).into_drawing_area();
        register_font();
        let legend = Legend::measure(
            &root,
            vec![LegendEntry {
                label: "without ADKRA".to_string(),
                swatch: Swatch::Line(0),
            }],
        )
        .expect("the bundled font measures");
        let series = [("without ADKRA", points.to_vec())];
        let (x_range, y_range) = ((0.0, 10.0), (0.0, 10.0));
        let (chart, corner) =
            place_legend(&root, &legend, &series, x_range, y_range).expect("in memory");
        // Wherever it went, it hides nothing there.
        assert_eq!(legend.free_corner(&chart, &series), corner);
        (corner, chart.y_range().end > y_range.1)
    };
    // A rising curve leaves the upper left empty.
    assert_eq!(
        corner_for(&[(0.0, 0.0), (10.0, 10.0)]),
        (Some(Corner::UpperLeft), false)
    );
    // A curve that starts high leaves the upper right.
    assert_eq!(
        corner_for(&[(0.0, 9.0), (5.0, 9.0), (10.0, 0.0)]),
        (Some(Corner::UpperRight), false)
    );
    // Falling to the middle and rising again: the bottom corners are free.
    assert_eq!(
        corner_for(&[(0.0, 10.0), (5.0, 0.0), (10.0, 10.0)]),
        (Some(Corner::LowerRight), false)
    );
    // A cross covers every corner: the axis grows a band on top.
    assert_eq!(
        corner_for(&[(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)]),
        (Some(Corner::UpperLeft), true)
    );
}

#[test]
fn region_svg_is_a_well_formed_picture_of_the_cells() {
    let region = NaoSim::default().success_region(&small_grid());
    let svg = region_svg(&region);
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    let n_cells = region.distances_cm.len() * region.angles_deg.len();
    // Each cell is one rectangle in its colour, plus the legend's swatch.
    assert_eq!(
        svg.matches(r##"fill="#3AA655""##).count(),
        region.n_success() + 1
    );
    assert_eq!(
        svg.matches(r##"fill="#D0D0D0""##).count(),
        n_cells - region.n_success() + 1
    );
    let texts = svg_texts(&svg);
    for expected in [
        REGION_TITLE,
        REGION_X_LABEL,
        REGION_Y_LABEL,
        "grip succeeds",
        "grip fails",
        "paper&apos;s box",
        "\u{2212}30",
    ] {
        assert!(texts.contains(&expected), "{expected:?} not in {texts:?}");
    }
    assert_balanced_tags(&svg);
}

#[test]
fn region_png_paints_success_and_failure_cells_and_the_paper_box() {
    let bytes = region_png(&NaoSim::default().success_region(&small_grid())).expect("draws");
    let (width, height, pixels) = decode(&bytes);
    assert_eq!((width, height), (WIDTH, HEIGHT));
    assert!(count(&pixels, SUCCESS_FILL) > 1000, "green success cells");
    assert!(count(&pixels, FAILURE_FILL) > 1000, "grey failure cells");
    assert!(count(&pixels, PAPER_STROKE) > 100, "dashed paper box");
}

#[test]
fn ticks_print_like_a_paper_figure() {
    assert_eq!(format_tick(5.0), "5");
    assert_eq!(format_tick(-25.0), "\u{2212}25");
    assert_eq!(format_tick(0.25), "0.25");
    assert_eq!(format_tick(-0.5), "\u{2212}0.5");
    assert_eq!(tick_count((0.0, 3.0), true), 4);
    assert_eq!(tick_count((0.0, 40.0), true), 8);
    assert_eq!(tick_count((0.0, 0.5), false), 8);
}

/// Every opened element is closed, in order (self-closing tags count as
/// both). Enough to catch a broken writer; not a full XML parser.
fn assert_balanced_tags(svg: &str) {
    let mut open: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("tag closes") + start;
        let tag = &rest[start + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop().as_deref(), Some(name), "closing {name}");
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().expect("tag has a name");
            open.push(name.to_string());
        }
        rest = &rest[end + 1..];
    }
    assert!(open.is_empty(), "unclosed: {open:?}");
}
