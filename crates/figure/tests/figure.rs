//! Rendering of multi-panel PNG figures.

use std::path::{Path, PathBuf};

use figure::{
    Band, BoxKind, Color, Figure, FigureError, FontError, Overlap, Panel, PixelRect, Series,
    SeriesStyle, TITLE_BAND_PX, VerticalLine, find_font,
};

// The benchmark's colours: its models' (Okabe–Ito blue, vermillion and bluish green) and the
// experimental data's (dark grey).
const MAT156_COLOR: Color = Color::rgb(0, 114, 178);
const EHTM_COLOR: Color = Color::rgb(213, 94, 0);
const VEXAT_COLOR: Color = Color::rgb(0, 158, 115);
const EXPERIMENT_COLOR: Color = Color::rgb(70, 70, 70);

/// The PNG file signature.
const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Width and height from the IHDR chunk of a PNG file, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(bytes[..8], PNG_SIGNATURE, "not a PNG file");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is not IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

/// `n + 1` points of `f` on `[a, b]`.
fn sampled(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|i| a + (b - a) * i as f64 / n as f64)
        .map(|x| (x, f(x)))
        .collect()
}

/// One series per model, scaled by `factor` per model so that they differ.
fn model_series(style: SeriesStyle, points: impl Fn(f64) -> Vec<(f64, f64)>) -> Vec<Series> {
    [
        ("MAT156", MAT156_COLOR, 0.92),
        ("EHTM", EHTM_COLOR, 1.0),
        ("VEXAT", VEXAT_COLOR, 1.06),
    ]
    .into_iter()
    .map(|(name, color, factor)| Series::new(name, points(factor), style, color))
    .collect()
}

/// Force vs time of a ramp lengthening: lines, experimental markers, an injury threshold.
fn force_time_panel() -> Panel {
    let force =
        |k: f64| move |t: f64| k * (1.0 - (-3.0 * t).exp()) * (1.0 + 0.4 * (t - 2.0).max(0.0));
    let mut series = model_series(SeriesStyle::Line, |k| sampled(0.0, 4.0, 400, force(k)));
    let data = sampled(0.0, 4.0, 20, force(1.02));
    series.push(Series::new(
        "Experiment",
        data,
        SeriesStyle::Markers,
        EXPERIMENT_COLOR,
    ));
    Panel {
        series,
        annotations: vec!["RMSE MAT156 0.071 fo".into(), "RMSE VEXAT 0.038 fo".into()],
        horizontal_lines: vec![(1.6, "injury threshold".into())],
        ..Panel::new("A. Active lengthening", "Time (s)", "Force (fo)")
    }
}

/// Force vs length: lines with markers.
fn force_length_panel() -> Panel {
    let active = |k: f64| move |l: f64| (-((l - 1.0) / (0.4 * k)).powi(2)).exp();
    let mut series = model_series(SeriesStyle::LineWithMarkers, |k| {
        sampled(0.5, 1.6, 12, active(k))
    });
    series.push(Series::new(
        "Experiment",
        sampled(0.55, 1.55, 9, active(1.1)),
        SeriesStyle::Markers,
        EXPERIMENT_COLOR,
    ));
    Panel {
        series,
        ..Panel::new("B. Force-length", "Length (lo)", "Force (fo)")
    }
}

/// Gain vs frequency on a log axis.
fn gain_panel() -> Panel {
    let gain = |k: f64| move |f: f64| k * (2.0 + 3.0 * f.ln());
    Panel {
        x_log: true,
        series: model_series(SeriesStyle::Line, |k| sampled(1.0, 90.0, 200, gain(k))),
        ..Panel::new("C. Gain", "Frequency (Hz)", "Gain (N/mm)")
    }
}

/// Phase vs frequency with a dashed series and an explicit range that clips data.
fn phase_panel() -> Panel {
    let phase = |k: f64| move |f: f64| k * 10.0 * f.sqrt();
    Panel {
        x_log: true,
        x_range: Some((1.0, 100.0)),
        y_range: Some((0.0, 90.0)),
        series: model_series(SeriesStyle::Dashed, |k| sampled(1.0, 100.0, 200, phase(k))),
        annotations: vec!["clipped at 90 deg".into()],
        ..Panel::new("D. Phase", "Frequency (Hz)", "Phase (deg)")
    }
}

fn sample_figure() -> Figure {
    let panels = vec![
        force_time_panel(),
        force_length_panel(),
        gain_panel(),
        phase_panel(),
    ];
    Figure::new("Sample benchmark figure", 2, panels)
}

#[test]
fn two_by_two_figure_is_a_png_of_the_documented_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("figure.png");
    let figure = sample_figure();
    figure.save_png(&path).unwrap();
    let (width, height) = figure.panel_size_px;
    let expected = (2 * width, TITLE_BAND_PX + 2 * height);
    assert_eq!(figure.size_px(), expected);
    assert_eq!(png_size(&path), expected);
    // To look at the figure: FIGURE_SAMPLE_PNG=/tmp/figure_sample.png cargo test ...
    if let Some(sample) = std::env::var_os("FIGURE_SAMPLE_PNG") {
        figure.save_png(sample).unwrap();
    }
}

#[test]
fn nan_points_empty_series_and_empty_panels_render() {
    let ragged = vec![
        (0.0, 1.0),
        (f64::NAN, 2.0),
        (1.0, f64::INFINITY),
        (2.0, f64::NEG_INFINITY),
        (3.0, 0.5),
        (4.0, 0.7),
    ];
    let series = vec![
        Series::new(
            "ragged",
            ragged.clone(),
            SeriesStyle::LineWithMarkers,
            VEXAT_COLOR,
        ),
        Series::new("empty", Vec::new(), SeriesStyle::Line, EHTM_COLOR),
    ];
    let nan_only = vec![Series::new(
        "nan",
        vec![(f64::NAN, f64::NAN)],
        SeriesStyle::Markers,
        MAT156_COLOR,
    )];
    let log_non_positive = vec![Series::new(
        "x <= 0",
        ragged,
        SeriesStyle::Dashed,
        MAT156_COLOR,
    )];
    let panels = vec![
        Panel {
            series,
            ..Panel::new("NaN", "x", "y")
        },
        Panel::default(),
        Panel {
            series: nan_only,
            horizontal_lines: vec![(f64::NAN, "nan line".into())],
            ..Panel::default()
        },
        Panel {
            series: log_non_positive,
            x_log: true,
            ..Panel::default()
        },
        Panel::new("no series", "", ""),
    ];
    let mut figure = Figure::new("", 3, panels);
    figure.panel_size_px = (300, 200);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ragged.png");
    figure.save_png(&path).unwrap();
    assert_eq!(
        png_size(&path),
        (3 * 300, 2 * 200),
        "no title band without a title"
    );
}

#[test]
fn font_error_names_every_tried_path() {
    let dir = tempfile::tempdir().unwrap();
    let tried = vec![
        dir.path().join("missing/DejaVuSans.ttf"),
        dir.path().join("Other.ttf"),
    ];
    let error = find_font(&tried).unwrap_err();
    assert!(
        matches!(&error, FontError::NotFound { tried: listed } if *listed == tried),
        "{error:?}"
    );
    let message = error.to_string();
    for path in &tried {
        assert!(message.contains(&path.display().to_string()), "{message}");
    }
    assert!(message.contains("MUSCLEBENCH_FONT"), "{message}");
    assert!(message.contains("fonts-dejavu-core"), "{message}");
}

#[test]
fn first_existing_font_candidate_is_chosen() {
    let dir = tempfile::tempdir().unwrap();
    let present = dir.path().join("font.ttf");
    std::fs::write(&present, b"not parsed here").unwrap();
    let candidates: Vec<PathBuf> = vec![
        dir.path().join("absent.ttf"),
        present.clone(),
        dir.path().into(),
    ];
    assert_eq!(find_font(&candidates).unwrap(), present);
}

#[test]
fn unwritable_file_is_named_in_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no/such/dir/figure.png");
    let figure = Figure::new("t", 1, vec![Panel::default()]);
    match figure.save_png(&path) {
        Err(error @ FigureError::Write { .. }) => {
            assert!(
                error.to_string().contains(&path.display().to_string()),
                "{error}"
            );
            let source = std::error::Error::source(&error)
                .and_then(|source| source.downcast_ref::<std::io::Error>())
                .expect("the I/O error is the source");
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected a write error, got {other:?}"),
    }
    let not_png = dir.path().join("figure.txt");
    assert!(matches!(
        figure.save_png(&not_png),
        Err(FigureError::NotPng { path }) if path == not_png
    ));
    assert!(!not_png.exists());
}

#[test]
fn invalid_range_and_layout_are_errors_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("figure.png");
    let log_from_zero = Panel {
        x_log: true,
        x_range: Some((0.0, 10.0)),
        ..Panel::new("gain", "", "")
    };
    let figure = Figure::new("t", 1, vec![log_from_zero]);
    assert!(matches!(
        figure.save_png(&path),
        Err(FigureError::InvalidRange { axis: "x", .. })
    ));
    let no_columns = Figure::new("t", 0, vec![Panel::default()]);
    assert!(matches!(
        no_columns.save_png(&path),
        Err(FigureError::InvalidLayout { .. })
    ));
    assert!(!path.exists());
}

/// A panel of the falls kind: categories on x, markers, a reference band and a marker line.
fn categorical_panel() -> Panel {
    let models = [("MAT156", MAT156_COLOR, 0.0), ("VEXAT", VEXAT_COLOR, 0.5)];
    let series = models
        .into_iter()
        .map(|(name, color, shift)| {
            let points = (0..4).map(|i| (f64::from(i), 2.0 + shift + 0.3 * f64::from(i)));
            Series::new(name, points.collect(), SeriesStyle::Markers, color)
        })
        .collect();
    Panel {
        series,
        x_categories: ["off", "relaxed", "braced", "reflex"]
            .map(String::from)
            .to_vec(),
        bands: vec![Band {
            label: "published mean ± SD".into(),
            y_low: 2.05,
            y_high: 3.77,
            color: EXPERIMENT_COLOR,
        }],
        vertical_lines: vec![VerticalLine {
            x: 1.5,
            label: "onset".into(),
        }],
        ..Panel::new("E. Categories", "control", "speed (m/s)")
    }
}

#[test]
fn no_legend_annotation_or_label_covers_data() {
    let mut figure = sample_figure();
    figure.panels.push(categorical_panel());
    let layout = figure.layout().unwrap();
    assert_eq!(layout.panels.len(), 5);
    assert_eq!(layout.overlaps(&figure), vec![]);
    let kinds: Vec<Vec<BoxKind>> = layout
        .panels
        .iter()
        .map(|p| p.boxes.iter().map(|b| b.kind).collect())
        .collect();
    assert_eq!(
        kinds[0],
        [BoxKind::Legend, BoxKind::Annotations, BoxKind::LineLabel(0)]
    );
    assert_eq!(kinds[4], [BoxKind::Legend]);
    for panel in &layout.panels {
        for placed in &panel.boxes {
            let (r, plot) = (placed.rect, panel.plot);
            assert!(
                r.left >= plot.left
                    && r.top >= plot.top
                    && r.left + r.width <= plot.left + plot.width
                    && r.top + r.height <= plot.top + plot.height,
                "{placed:?} inside {plot:?}"
            );
        }
    }
    // Category i sits at x = i, half a category from each end.
    assert_eq!(layout.panels[4].x_range, (-0.5, 3.5));
}

#[test]
fn the_layout_projects_points_as_documented_and_finds_a_covering_box() {
    let figure = Figure::new("", 1, vec![force_length_panel()]);
    let mut layout = figure.layout().unwrap();
    let panel = &mut layout.panels[0];
    let (plot, (x0, x1), (y0, y1)) = (panel.plot, panel.x_range, panel.y_range);
    // The data point at the middle of both ranges is drawn at the middle of the plot.
    let middle = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (px, py) = panel.pixel(middle).unwrap();
    assert!((px - (plot.left + plot.width / 2.0)).abs() < 1e-9);
    assert!((py - (plot.top + plot.height / 2.0)).abs() < 1e-9);
    assert_eq!(panel.pixel((f64::NAN, 1.0)), None);
    // A legend moved over the first experimental marker is reported.
    let marker = figure.panels[0].series[3].points[0];
    let (mx, my) = panel.pixel(marker).unwrap();
    panel.boxes[0].rect = PixelRect {
        left: mx - 1.0,
        top: my - 1.0,
        width: 2.0,
        height: 2.0,
    };
    let overlaps = layout.overlaps(&figure);
    assert!(
        overlaps.contains(&Overlap {
            panel: 0,
            kind: BoxKind::Legend,
            series: 3,
            point: 0
        }),
        "{overlaps:?}"
    );
}

#[test]
fn data_filling_the_plot_get_headroom_for_the_legend() {
    // A zigzag between 0 and 1 over the whole width leaves no free corner.
    let zigzag = (0..=60).map(|i| (f64::from(i), f64::from(i % 2))).collect();
    let panel = Panel {
        series: vec![Series::new(
            "zigzag",
            zigzag,
            SeriesStyle::Line,
            MAT156_COLOR,
        )],
        y_range: Some((0.0, 1.0)),
        ..Panel::new("full", "x", "y")
    };
    let figure = Figure::new("", 1, vec![panel]);
    let layout = figure.layout().unwrap();
    let panel = &layout.panels[0];
    assert_eq!(panel.y_range.0, 0.0);
    assert!(
        panel.y_range.1 > 1.0 && panel.y_range.1 <= 2.0,
        "{:?}",
        panel.y_range
    );
    let top_of_data = panel.pixel((0.0, 1.0)).unwrap().1;
    let legend = panel.boxes[0].rect;
    assert!(legend.top + legend.height < top_of_data);
    assert_eq!(layout.overlaps(&figure), vec![]);
}

#[test]
fn a_legend_that_cannot_fit_is_an_error_and_writes_nothing() {
    let series = (0..60)
        .map(|i| {
            let points = vec![(0.0, f64::from(i)), (1.0, f64::from(i))];
            Series::new(
                format!("series {i}"),
                points,
                SeriesStyle::Line,
                MAT156_COLOR,
            )
        })
        .collect();
    let figure = Figure {
        panel_size_px: (300, 200),
        ..Figure::new(
            "",
            1,
            vec![Panel {
                series,
                ..Panel::new("crowded", "x", "y")
            }],
        )
    };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("crowded.png");
    let error = figure.save_png(&file).unwrap_err();
    assert!(
        matches!(&error, FigureError::Crowded { panel } if panel == "crowded"),
        "{error}"
    );
    assert!(!file.exists());
}
