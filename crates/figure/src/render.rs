//! Drawing of a [`Figure`] with plotters, at [`SUPERSAMPLING`] times the output size.

use std::path::Path;

use ab_glyph::FontRef;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_bitmap::BitMapBackendError;

use crate::font::FONT_FAMILY;
use crate::geometry::{Bounds, Corner, End, format_tick};
use crate::raster::{SUPERSAMPLING, render_png};
use crate::{Figure, FigureError, Panel, Series, SeriesStyle};

/// Sizes of the figure's elements, in pixels.
struct Metrics {
    /// Font size of the figure title.
    title_font: u32,
    /// Font size of a panel title.
    panel_title_font: u32,
    /// Font size of the axis descriptions.
    axis_desc_font: u32,
    /// Font size of tick labels, legend, annotations and reference-line labels.
    small_font: u32,
    /// Margin around each panel's chart.
    panel_margin: u32,
    /// Height of the area under the plot for tick labels and the x description.
    x_label_area: u32,
    /// Width of the area left of the plot for tick labels and the y description.
    y_label_area: u32,
    /// Stroke width of axes, grid and frames.
    thin_line: u32,
    /// Stroke width of series lines.
    line_width: u32,
    /// Length of the tick marks.
    tick_mark: i32,
    /// Radius of series markers.
    marker_radius: i32,
    /// Dash length and gap of dashed series.
    dash: (i32, i32),
    /// Dash length and gap of horizontal reference lines.
    reference_dash: (i32, i32),
    /// Width of a legend glyph.
    glyph_width: i32,
    /// Padding inside the annotation and label boxes.
    box_padding: i32,
    /// Distance of the annotation box from the plot's edges.
    box_inset: i32,
    /// Vertical gap between annotation lines.
    line_gap: i32,
}

impl Metrics {
    /// All sizes multiplied by `k`.
    const fn scaled(self, k: u32) -> Self {
        let i = k as i32;
        Self {
            title_font: self.title_font * k,
            panel_title_font: self.panel_title_font * k,
            axis_desc_font: self.axis_desc_font * k,
            small_font: self.small_font * k,
            panel_margin: self.panel_margin * k,
            x_label_area: self.x_label_area * k,
            y_label_area: self.y_label_area * k,
            thin_line: self.thin_line * k,
            line_width: self.line_width * k,
            tick_mark: self.tick_mark * i,
            marker_radius: self.marker_radius * i,
            dash: (self.dash.0 * i, self.dash.1 * i),
            reference_dash: (self.reference_dash.0 * i, self.reference_dash.1 * i),
            glyph_width: self.glyph_width * i,
            box_padding: self.box_padding * i,
            box_inset: self.box_inset * i,
            line_gap: self.line_gap * i,
        }
    }
}

/// The sizes in the written image.
const OUTPUT: Metrics = Metrics {
    title_font: 24,
    panel_title_font: 19,
    axis_desc_font: 16,
    small_font: 14,
    panel_margin: 10,
    x_label_area: 50,
    y_label_area: 66,
    thin_line: 1,
    line_width: 2,
    tick_mark: 4,
    marker_radius: 3,
    dash: (8, 5),
    reference_dash: (6, 4),
    glyph_width: 24,
    box_padding: 5,
    box_inset: 10,
    line_gap: 3,
};

/// The sizes drawn.
const M: Metrics = OUTPUT.scaled(SUPERSAMPLING);

/// Approximate number of tick labels per axis.
const TICKS_PER_AXIS: usize = 6;

/// Text colour.
const TEXT_COLOR: RGBColor = RGBColor(20, 20, 20);
/// Colour of horizontal reference lines and their labels.
const REFERENCE_COLOR: RGBColor = RGBColor(150, 30, 30);
/// Opacity of the white behind the legend, annotations and line labels.
const BACKDROP_OPACITY: f64 = 0.85;

/// The chart of a panel: a linear or logarithmic x axis, a linear y axis.
type Chart<'a, DB, X> = ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>;

/// Draws `figure` and writes it to `path` as a PNG file.
pub(crate) fn save_png(
    figure: &Figure,
    path: &Path,
    font: &'static FontRef<'static>,
) -> Result<(), FigureError> {
    let bounds = figure
        .panels
        .iter()
        .map(Bounds::of)
        .collect::<Result<Vec<_>, _>>()?;
    render_png(path, figure.size_px(), font, |canvas| {
        draw_figure(figure, &bounds, canvas)
    })
}

/// Draws the title band and the grid of panels on `root`.
fn draw_figure<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    figure: &Figure,
    bounds: &[Bounds],
    root: &DrawingArea<DB, Shift>,
) -> Result<(), FigureError> {
    let (band, body) = root.split_vertically(figure.title_band_px() * SUPERSAMPLING);
    draw_title(&band, &figure.title)?;
    let cells = body.split_evenly((figure.rows(), figure.columns));
    for ((cell, panel), bounds) in cells.iter().zip(&figure.panels).zip(bounds) {
        draw_panel(cell, panel, *bounds)?;
    }
    Ok(())
}

/// Writes `title` centred in `band`.
fn draw_title<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    band: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(), FigureError> {
    if title.is_empty() {
        return Ok(());
    }
    let (width, height) = band.dim_in_pixel();
    let style = text_style(M.title_font).pos(Pos::new(HPos::Center, VPos::Center));
    let centre = (px(width) / 2, px(height) / 2);
    band.draw(&Text::new(title, centre, style))
        .map_err(FigureError::Backend)
}

/// Draws one panel in its grid cell.
fn draw_panel<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    bounds: Bounds,
) -> Result<(), FigureError> {
    let x = bounds.x.lo..bounds.x.hi;
    if bounds.x.log {
        let ticks = bounds.x.log_ticks();
        let x = x.log_scale().with_key_points(ticks.labelled);
        draw_chart(cell, panel, bounds, x.with_light_points(ticks.minor))
    } else {
        draw_chart(cell, panel, bounds, x)
    }
}

/// Draws one panel with the x axis `x` (linear or logarithmic).
fn draw_chart<DB, X>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    bounds: Bounds,
    x: X,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError>,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(cell);
    builder
        .margin(M.panel_margin)
        .x_label_area_size(M.x_label_area)
        .y_label_area_size(M.y_label_area);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, text_style(M.panel_title_font));
    }
    let mut chart = builder
        .build_cartesian_2d(x, bounds.y.lo..bounds.y.hi)
        .map_err(FigureError::Backend)?;
    let boxes = BoxCorners::of(panel, bounds);
    draw_mesh(&mut chart, panel)?;
    draw_horizontal_lines(&mut chart, panel, bounds)?;
    for series in &panel.series {
        draw_series(&mut chart, series, bounds)?;
    }
    draw_line_labels(&mut chart, panel, bounds, &boxes.taken())?;
    if let Some(corner) = boxes.legend {
        draw_legend(&mut chart, corner)?;
    }
    if let Some(corner) = boxes.annotations {
        draw_annotations(&chart, &panel.annotations, corner)?;
    }
    Ok(())
}

/// Where a panel's legend and annotation boxes go: the emptiest corners.
struct BoxCorners {
    /// Corner of the legend, if any series has a label.
    legend: Option<Corner>,
    /// Corner of the annotations, if there are any.
    annotations: Option<Corner>,
}

impl BoxCorners {
    /// The legend in the emptiest corner, the annotations in the next emptiest.
    fn of(panel: &Panel, bounds: Bounds) -> Self {
        let corners = bounds.corners_by_emptiness(panel);
        let has_legend = panel.series.iter().any(|s| !s.label.is_empty());
        let has_annotations = !panel.annotations.is_empty();
        Self {
            legend: has_legend.then_some(corners[0]),
            annotations: has_annotations.then_some(corners[usize::from(has_legend)]),
        }
    }

    /// The corners holding a box.
    fn taken(&self) -> Vec<Corner> {
        self.legend.into_iter().chain(self.annotations).collect()
    }
}

/// Draws axes, tick labels, axis descriptions and a light grid (with minor lines on a
/// logarithmic axis, whose ticks carry them).
fn draw_mesh<'a, DB, X>(chart: &mut Chart<'a, DB, X>, panel: &Panel) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let formatter = |v: &f64| format_tick(*v);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(TICKS_PER_AXIS)
        .y_labels(TICKS_PER_AXIS)
        .x_label_formatter(&formatter)
        .y_label_formatter(&formatter)
        .label_style(text_style(M.small_font))
        .axis_desc_style(text_style(M.axis_desc_font))
        .set_all_tick_mark_size(M.tick_mark)
        .bold_line_style(BLACK.mix(0.1).stroke_width(M.thin_line))
        .light_line_style(BLACK.mix(0.04).stroke_width(M.thin_line))
        .max_light_lines(0)
        .axis_style(TEXT_COLOR.stroke_width(M.thin_line))
        .draw()
        .map_err(FigureError::Backend)
}

/// The panel's horizontal reference lines inside the y range, as their two ends and label.
fn visible_lines(panel: &Panel, bounds: Bounds) -> impl Iterator<Item = ([(f64, f64); 2], &str)> {
    panel
        .horizontal_lines
        .iter()
        .filter(move |(y, _)| bounds.y.contains(*y))
        .map(move |(y, label)| ([(bounds.x.lo, *y), (bounds.x.hi, *y)], label.as_str()))
}

/// Draws the panel's dashed horizontal reference lines (those inside the y range).
fn draw_horizontal_lines<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    panel: &Panel,
    bounds: Bounds,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (dash, gap) = M.reference_dash;
    let style = REFERENCE_COLOR.stroke_width(M.thin_line);
    for (ends, _) in visible_lines(panel, bounds) {
        chart
            .draw_series(DashedLineSeries::new(ends, dash, gap, style))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Writes the labels of the visible reference lines, each above the end of its line with
/// less data and no box (`taken` corners).
fn draw_line_labels<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    panel: &Panel,
    bounds: Bounds,
    taken: &[Corner],
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let labelled = visible_lines(panel, bounds).filter(|(_, label)| !label.is_empty());
    for (ends, label) in labelled {
        let end = bounds.label_end(panel, ends[0].1, taken);
        draw_line_label(chart, label, end, ends)?;
    }
    Ok(())
}

/// Writes `label` on a white backdrop just above `end` of the line between `ends`.
fn draw_line_label<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    label: &str,
    end: End,
    ends: [(f64, f64); 2],
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let style = text_style(M.small_font).color(&REFERENCE_COLOR);
    let (width, height) = chart
        .plotting_area()
        .estimate_text_size(label, &style)
        .map_err(FigureError::Backend)?;
    let (width, height) = (px(width), px(height));
    let (anchor, left) = match end {
        End::Left => (ends[0], M.box_padding),
        End::Right => (ends[1], -M.box_padding - width),
    };
    let bottom = -px(M.thin_line);
    let top = bottom - height;
    let half_padding = M.box_padding / 2;
    let backdrop = Rectangle::new(
        [
            (left - half_padding, top),
            (left + width + half_padding, bottom),
        ],
        WHITE.mix(BACKDROP_OPACITY).filled(),
    );
    let text =
        EmptyElement::at(anchor) + backdrop + Text::new(label.to_owned(), (left, top), style);
    chart
        .draw_series(std::iter::once(text))
        .map_err(FigureError::Backend)?;
    Ok(())
}

/// Draws one series (lines clipped to the plot, markers inside it) and its legend entry.
fn draw_series<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    series: &Series,
    bounds: Bounds,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let color = rgb(series.color);
    let line = color.stroke_width(M.line_width);
    let runs = || bounds.clipped_runs(&series.points);
    match series.style {
        SeriesStyle::Line | SeriesStyle::LineWithMarkers => {
            for run in runs() {
                chart
                    .draw_series(LineSeries::new(run, line))
                    .map_err(FigureError::Backend)?;
            }
        }
        SeriesStyle::Dashed => {
            let (dash, gap) = M.dash;
            for run in runs() {
                chart
                    .draw_series(DashedLineSeries::new(run, dash, gap, line))
                    .map_err(FigureError::Backend)?;
            }
        }
        SeriesStyle::Markers => {}
    }
    if matches!(
        series.style,
        SeriesStyle::Markers | SeriesStyle::LineWithMarkers
    ) {
        let markers = bounds.inside(series).into_iter();
        chart
            .draw_series(markers.map(|p| Circle::new(p, M.marker_radius, color.filled())))
            .map_err(FigureError::Backend)?;
    }
    add_legend_entry(chart, series)
}

/// Registers the series' legend entry (none for an empty label).
fn add_legend_entry<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    series: &Series,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    if series.label.is_empty() {
        return Ok(());
    }
    let (style, color) = (series.style, rgb(series.color));
    chart
        .draw_series(std::iter::empty::<EmptyElement<(f64, f64), DB>>())
        .map_err(FigureError::Backend)?
        .label(series.label.as_str())
        .legend(move |origin| legend_glyph(style, color, origin));
    Ok(())
}

/// The legend sample of a series style at `origin`: two line segments (one continuous line,
/// or two dashes) and a marker in the middle, the parts the style lacks drawn transparent.
fn legend_glyph<'a, DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a>(
    style: SeriesStyle,
    color: RGBColor,
    origin: (i32, i32),
) -> impl IntoDynElement<'a, DB, (i32, i32)> {
    let has_line = style != SeriesStyle::Markers;
    let has_marker = matches!(style, SeriesStyle::Markers | SeriesStyle::LineWithMarkers);
    let gap = if style == SeriesStyle::Dashed {
        M.glyph_width / 4
    } else {
        0
    };
    let first_end = (M.glyph_width - gap) / 2;
    let part = |shown: bool, filled: bool| ShapeStyle {
        color: if shown { color.to_rgba() } else { TRANSPARENT },
        filled,
        stroke_width: M.line_width,
    };
    let segment =
        |from: i32, to: i32| PathElement::new(vec![(from, 0), (to, 0)], part(has_line, false));
    EmptyElement::at(origin)
        + segment(0, first_end)
        + segment(first_end + gap, M.glyph_width)
        + Circle::new(
            (M.glyph_width / 2, 0),
            M.marker_radius,
            part(has_marker, true),
        )
}

/// Draws the legend of the labelled series in `corner` of the plot.
fn draw_legend<'a, DB, X>(chart: &mut Chart<'a, DB, X>, corner: Corner) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_series_labels()
        .position(legend_position(corner))
        .margin(M.box_inset)
        .legend_area_size(M.glyph_width + 2 * M.box_padding)
        .label_font(text_style(M.small_font))
        .background_style(WHITE.mix(BACKDROP_OPACITY))
        .border_style(BLACK.mix(0.3).stroke_width(M.thin_line))
        .draw()
        .map_err(FigureError::Backend)
}

/// plotters' legend position for a corner.
fn legend_position(corner: Corner) -> SeriesLabelPosition {
    match corner {
        Corner::UpperRight => SeriesLabelPosition::UpperRight,
        Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
        Corner::LowerRight => SeriesLabelPosition::LowerRight,
        Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
    }
}

/// Writes the annotation lines (at least one) in a framed box in `corner` of the plot.
fn draw_annotations<'a, DB, X>(
    chart: &Chart<'a, DB, X>,
    lines: &[String],
    corner: Corner,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let area = chart.plotting_area().strip_coord_spec();
    let style = text_style(M.small_font);
    let mut text_width = 0;
    let mut line_height = 0;
    for line in lines {
        let (width, height) = area
            .estimate_text_size(line, &style)
            .map_err(FigureError::Backend)?;
        text_width = text_width.max(px(width));
        line_height = line_height.max(px(height) + M.line_gap);
    }
    let count = i32::try_from(lines.len()).unwrap_or(i32::MAX);
    let size = (
        text_width + 2 * M.box_padding,
        line_height.saturating_mul(count) - M.line_gap + 2 * M.box_padding,
    );
    let (x0, y0) = box_origin(area.dim_in_pixel(), size, corner);
    let frame = [(x0, y0), (x0 + size.0, y0 + size.1)];
    let border = BLACK.mix(0.3).stroke_width(M.thin_line);
    area.draw(&Rectangle::new(frame, WHITE.mix(BACKDROP_OPACITY).filled()))
        .map_err(FigureError::Backend)?;
    area.draw(&Rectangle::new(frame, border))
        .map_err(FigureError::Backend)?;
    for (row, line) in (0..).zip(lines) {
        let origin = (x0 + M.box_padding, y0 + M.box_padding + row * line_height);
        area.draw(&Text::new(line.as_str(), origin, style.clone()))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Top-left pixel of a box of `size` placed in `corner` of an area of `area` pixels.
fn box_origin(area: (u32, u32), size: (i32, i32), corner: Corner) -> (i32, i32) {
    let x = if corner.is_right() {
        px(area.0) - size.0 - M.box_inset
    } else {
        M.box_inset
    };
    let y = if corner.is_top() {
        M.box_inset
    } else {
        px(area.1) - size.1 - M.box_inset
    };
    (x, y)
}

/// The figure font at `size` pixels in the text colour.
fn text_style(size: u32) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().color(&TEXT_COLOR)
}

/// plotters' colour for a palette colour.
fn rgb(color: crate::Color) -> RGBColor {
    RGBColor(color.r, color.g, color.b)
}

/// A pixel length as a coordinate.
fn px(length: u32) -> i32 {
    i32::try_from(length).unwrap_or(i32::MAX)
}
