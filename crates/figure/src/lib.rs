//! Multi-panel PNG figures in the style of a paper's figures: a declarative description
//! ([`Figure`] of [`Panel`]s of [`Series`]) rendered with plotters' pure-Rust bitmap
//! backend.
//!
//! Each series has its own [`Color`]; the caller picks them (the benchmark gives each muscle
//! model a fixed colour so that all its figures agree). Points that are not finite are
//! skipped (a NaN breaks a line), empty series and panels render as empty axes, and ranges
//! left as `None` cover the data with a small margin.
//!
//! ```
//! use figure::{Color, Figure, Panel, Series, SeriesStyle};
//!
//! let parabola = (0..=20).map(|i| f64::from(i) / 10.0).map(|x| (x, x * x)).collect();
//! let panel = Panel {
//!     series: vec![Series::new(
//!         "x²",
//!         parabola,
//!         SeriesStyle::LineWithMarkers,
//!         Color::rgb(0, 114, 178),
//!     )],
//!     horizontal_lines: vec![(2.0, "threshold".into())],
//!     ..Panel::new("A parabola", "x", "y")
//! };
//! let figure = Figure::new("One panel", 1, vec![panel]);
//! let dir = tempfile::tempdir()?;
//! let file = dir.path().join("parabola.png");
//! figure.save_png(&file)?;
//! assert_eq!(figure.size_px(), (520, 420));
//! assert!(std::fs::metadata(&file)?.len() > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Layout
//! A figure is a grid of `columns` × [`Figure::rows`] cells of `panel_size_px` each, below a
//! title band of [`TITLE_BAND_PX`] pixels when the title is not empty; [`Figure::size_px`]
//! gives the resulting image size. Each panel has its title on top, tick labels and axis
//! descriptions at the left and bottom, a legend (its labelled series, bands and vertical
//! lines) and a box of its annotations. No legend, annotation or line label covers a plotted
//! point or line: [`Figure::layout`] places each where it keeps clear of the data as drawn,
//! and [`FigureLayout::overlaps`] checks it. Horizontal and vertical reference lines are
//! dashed; bands are shaded under the series. A logarithmic x axis is labelled at decades (or
//! 1-2-5 / 1…9 multiples when it spans too few) with minor grid lines; a categorical one
//! ([`Panel::x_categories`]) by its category names.
//!
//! The image is drawn at twice its size and averaged down, which antialiases lines, markers
//! and text; it is written only once completely drawn.
//!
//! # Fonts
//! Text is drawn with a TrueType font found at run time, see [`font_candidates`] and
//! [`FONT_ENV_VAR`].

mod font;
mod geometry;
mod layout;
mod legend;
mod metrics;
mod placement;
mod raster;
mod render;
mod text;

use std::path::{Path, PathBuf};

use plotters::drawing::DrawingAreaErrorKind;
use plotters_backend::DrawingErrorKind;
use plotters_bitmap::BitMapBackendError;

pub use font::{FONT_ENV_VAR, FontError, ensure_font, find_font, font_candidates};
pub use layout::{BoxKind, FigureLayout, Overlap, PanelLayout, PixelRect, PlacedBox};

/// Height in pixels of the band that holds the figure title (absent when the title is empty).
pub const TITLE_BAND_PX: u32 = 40;

/// Radius in pixels of a series' markers in the written image.
pub const MARKER_RADIUS_PX: u32 = 3;

/// Width in pixels of a series' lines in the written image.
pub const LINE_WIDTH_PX: u32 = 2;

/// The size of one panel, in pixels, of a [`Figure::new`].
pub const DEFAULT_PANEL_SIZE_PX: (u32, u32) = (520, 380);

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
}

impl Color {
    /// The colour with these components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A solid line through the points.
    #[default]
    Line,
    /// A dashed line through the points.
    Dashed,
    /// A filled circle at each point.
    Markers,
    /// A solid line with a filled circle at each point.
    LineWithMarkers,
}

impl SeriesStyle {
    /// Whether the style draws a line (solid or dashed) through the points.
    pub fn has_line(self) -> bool {
        self != Self::Markers
    }

    /// Whether the style draws a marker at each point.
    pub fn has_markers(self) -> bool {
        matches!(self, Self::Markers | Self::LineWithMarkers)
    }
}

/// One data series of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty label gives no legend entry.
    pub label: String,
    /// The `(x, y)` points in drawing order; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// How the points are drawn.
    pub style: SeriesStyle,
    /// Colour of the line and markers.
    pub color: Color,
}

impl Series {
    /// A series from its parts.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: SeriesStyle,
        color: Color,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            style,
            color,
        }
    }
}

/// One panel (a set of axes) of a figure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Description of the horizontal axis (may be empty).
    pub x_label: String,
    /// Description of the vertical axis (may be empty).
    pub y_label: String,
    /// Horizontal range; `None` covers the data with a margin.
    pub x_range: Option<(f64, f64)>,
    /// Vertical range; `None` covers the data inside the horizontal range and the
    /// horizontal lines, with a margin.
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic horizontal axis (e.g. frequency); points with `x <= 0` are skipped.
    pub x_log: bool,
    /// The series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Text lines drawn in a corner of the plot, e.g. `"RMSE 0.05 fo"`.
    pub annotations: Vec<String>,
    /// Dashed horizontal reference lines `(y, label)` across the plot, e.g. injury
    /// thresholds; the label (may be empty) is written beside the line where it covers no
    /// data, legend or annotation, preferably above its right end.
    pub horizontal_lines: Vec<(f64, String)>,
    /// Dashed vertical marker lines across the plot, e.g. the onset of a pulse; a labelled
    /// one has a legend entry.
    pub vertical_lines: Vec<VerticalLine>,
    /// Shaded horizontal bands across the plot, e.g. a published mean ± SD, drawn under the
    /// series; a labelled one has a legend entry.
    pub bands: Vec<Band>,
    /// Names of the categories of a categorical horizontal axis: when not empty, category
    /// `i` sits at `x = i` and is labelled by its name, and the automatic x range is
    /// `-0.5..n - 0.5`. Use [`SeriesStyle::Markers`] for categorical data.
    pub x_categories: Vec<String>,
}

/// A dashed vertical line at `x` across a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalLine {
    /// Where the line is, in data units of the horizontal axis.
    pub x: f64,
    /// Legend entry; an empty label gives none.
    pub label: String,
}

/// A shaded horizontal band between `y_low` and `y_high` across a panel, e.g. mean ± SD.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Legend entry; an empty label gives none.
    pub label: String,
    /// Lower edge, in data units of the vertical axis.
    pub y_low: f64,
    /// Upper edge, in data units of the vertical axis.
    pub y_high: f64,
    /// Colour of the shade (drawn translucent) and of its legend sample.
    pub color: Color,
}

impl Panel {
    /// An empty panel with a title and axis descriptions, automatic linear ranges.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
}

/// A titled grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title in a band above the panels; an empty title gives no band.
    pub title: String,
    /// Number of panels per row (at least 1).
    pub columns: usize,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Width and height of each panel in pixels.
    pub panel_size_px: (u32, u32),
}

impl Figure {
    /// A figure with panels of [`DEFAULT_PANEL_SIZE_PX`].
    pub fn new(title: impl Into<String>, columns: usize, panels: Vec<Panel>) -> Self {
        Self {
            title: title.into(),
            columns,
            panels,
            panel_size_px: DEFAULT_PANEL_SIZE_PX,
        }
    }

    /// Number of rows of the grid: `ceil(panels / columns)`, at least 1.
    pub fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns.max(1)).max(1)
    }

    /// Height of the title band: [`TITLE_BAND_PX`], or 0 for an empty title.
    pub fn title_band_px(&self) -> u32 {
        if self.title.is_empty() {
            0
        } else {
            TITLE_BAND_PX
        }
    }

    /// Size of the image in pixels: `columns * panel width` by
    /// `title band + rows * panel height`.
    pub fn size_px(&self) -> (u32, u32) {
        let (width, height) = self.panel_size_px;
        let columns = u32::try_from(self.columns).unwrap_or(u32::MAX);
        let rows = u32::try_from(self.rows()).unwrap_or(u32::MAX);
        (
            columns.saturating_mul(width),
            rows.saturating_mul(height)
                .saturating_add(self.title_band_px()),
        )
    }

    /// Renders the figure and writes it as a PNG file (the name must end in `.png`). The
    /// file is written only once the whole figure has been drawn.
    ///
    /// # Errors
    /// [`FigureError::InvalidLayout`] for zero columns or an empty panel size,
    /// [`FigureError::InvalidRange`] for an unusable explicit range,
    /// [`FigureError::Crowded`] when a panel's boxes find no room clear of its data,
    /// [`FigureError::Font`]
    /// when no font can be registered, [`FigureError::Backend`] when plotting fails,
    /// [`FigureError::NotPng`] when the name does not end in `.png`, [`FigureError::Write`]
    /// when the file cannot be created and [`FigureError::Encode`] when the PNG cannot be
    /// encoded or written.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), FigureError> {
        self.check_size()?;
        render::save_png(self, path.as_ref(), font::figure_font()?)
    }

    /// Where each panel's plot, legend, annotation box and line labels go, in pixels of the
    /// written image, as [`Figure::save_png`] draws them: each box where it keeps clear of
    /// the plotted data, preferably in a corner (upper right, upper left, lower right,
    /// lower left, in that order), the legend in up to three columns, and the vertical range
    /// extended upwards (by steps of a tenth, at most doubled) when there is no such place.
    ///
    /// # Errors
    /// As [`Figure::save_png`], without the file errors.
    pub fn layout(&self) -> Result<FigureLayout, FigureError> {
        self.check_size()?;
        Ok(FigureLayout::of(&layout::plan(self, font::figure_font()?)?))
    }

    /// [`FigureError::InvalidLayout`] for zero columns or an empty panel size.
    fn check_size(&self) -> Result<(), FigureError> {
        if self.columns == 0 || self.panel_size_px.0 == 0 || self.panel_size_px.1 == 0 {
            return Err(FigureError::InvalidLayout {
                columns: self.columns,
                panel_size_px: self.panel_size_px,
            });
        }
        Ok(())
    }
}

/// Why a figure could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// No font could be found or registered.
    #[error(transparent)]
    Font(#[from] FontError),
    /// The file name does not end in `.png`.
    #[error("cannot write figure {}: the file name must end in .png", path.display())]
    NotPng {
        /// The file.
        path: PathBuf,
    },
    /// The PNG file cannot be created (a missing directory, no permission).
    #[error("cannot write figure {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The image cannot be encoded as PNG or written to its file.
    #[error("cannot write figure {}: {source}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The bitmap backend's error.
        #[source]
        source: DrawingErrorKind<BitMapBackendError>,
    },
    /// plotters failed while drawing.
    #[error("plotting backend error: {0}")]
    Backend(#[source] DrawingAreaErrorKind<BitMapBackendError>),
    /// An explicit axis range is not finite, empty or reversed, or not positive on a
    /// logarithmic axis.
    #[error("panel {panel:?}: invalid {axis} range {lo}..{hi}")]
    InvalidRange {
        /// Title of the panel.
        panel: String,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Lower end given.
        lo: f64,
        /// Upper end given.
        hi: f64,
    },
    /// A panel's legend, annotations and line labels cannot all be placed clear of its
    /// data, even with its vertical range doubled (too many entries for the panel's size).
    #[error(
        "panel {panel:?}: its legend, annotations and line labels do not fit clear of the \
         data; use larger panels or fewer labelled series"
    )]
    Crowded {
        /// Title of the panel.
        panel: String,
    },
    /// The figure has no columns or its panels have no area.
    #[error(
        "invalid figure layout: {columns} columns of {}x{} px panels",
        panel_size_px.0,
        panel_size_px.1
    )]
    InvalidLayout {
        /// Columns given.
        columns: usize,
        /// Panel size given.
        panel_size_px: (u32, u32),
    },
}
