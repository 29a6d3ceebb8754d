//! Drawing of a [`Figure`] with plotters, at [`SUPERSAMPLING`] times the output size, after
//! its layout is planned (see [`crate::layout`]).

use std::path::Path;

use ab_glyph::FontRef;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_bitmap::BitMapBackendError;

use crate::font::FONT_FAMILY;
use crate::geometry::{Bounds, format_tick};
use crate::layout::{self, FigureLayout, PanelPlan};
use crate::legend::{self, Arrangement, Sample};
use crate::metrics::{M, px};
use crate::placement::Rect;
use crate::raster::{SUPERSAMPLING, render_png};
use crate::{Figure, FigureError, Panel, Series, SeriesStyle};

/// Approximate number of tick labels per axis.
const TICKS_PER_AXIS: usize = 6;

/// Text colour.
const TEXT_COLOR: RGBColor = RGBColor(20, 20, 20);
/// Colour of reference lines and their labels.
const REFERENCE_COLOR: RGBColor = RGBColor(150, 30, 30);
/// Opacity of the white behind the legend, annotations and line labels.
const BACKDROP_OPACITY: f64 = 0.85;
/// Opacity of a band's shade.
const BAND_OPACITY: f64 = 0.18;

/// The chart of a panel: a linear or logarithmic x axis, a linear y axis.
type Chart<'a, DB, X> = ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>;

/// Draws `figure` and writes it to `path` as a PNG file; nothing is written when a box of
/// the planned layout would cover data.
pub(crate) fn save_png(
    figure: &Figure,
    path: &Path,
    font: &'static FontRef<'static>,
) -> Result<(), FigureError> {
    let plans = layout::plan(figure, font)?;
    if let Some(overlap) = FigureLayout::of(&plans).overlaps(figure).first() {
        return Err(FigureError::Crowded {
            panel: figure.panels[overlap.panel].title.clone(),
        });
    }
    render_png(path, figure.size_px(), font, |canvas| {
        draw_figure(figure, &plans, canvas)
    })
}

/// Draws the title band and the panels on `root`.
fn draw_figure<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    figure: &Figure,
    plans: &[PanelPlan],
    root: &DrawingArea<DB, Shift>,
) -> Result<(), FigureError> {
    let (band, _) = root.split_vertically(figure.title_band_px() * SUPERSAMPLING);
    draw_title(&band, &figure.title)?;
    for (panel, plan) in figure.panels.iter().zip(plans) {
        draw_caption(root, panel, plan)?;
        let chart = plan.frame.chart;
        let area = root.clone().shrink(
            (chart.x0, chart.y0),
            (width(chart).max(0) as u32, height(chart).max(0) as u32),
        );
        draw_panel(&area, panel, plan)?;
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

/// Writes the panel's title centred at the top of its cell.
fn draw_caption<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    root: &DrawingArea<DB, Shift>,
    panel: &Panel,
    plan: &PanelPlan,
) -> Result<(), FigureError> {
    if panel.title.is_empty() {
        return Ok(());
    }
    let inner = plan.frame.inner;
    let style = text_style(M.panel_title_font).pos(Pos::new(HPos::Center, VPos::Top));
    let top_centre = ((inner.x0 + inner.x1) / 2, inner.y0);
    root.draw(&Text::new(panel.title.as_str(), top_centre, style))
        .map_err(FigureError::Backend)
}

/// Draws one panel's chart in `area` (the plot and its tick-label areas).
fn draw_panel<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    plan: &PanelPlan,
) -> Result<(), FigureError> {
    let bounds = plan.placement.bounds;
    let x = bounds.x.lo..bounds.x.hi;
    if bounds.x.log {
        let ticks = bounds.x.log_ticks();
        let x = x.log_scale().with_key_points(ticks.labelled);
        draw_chart(area, panel, plan, x.with_light_points(ticks.minor))
    } else {
        draw_chart(area, panel, plan, x)
    }
}

/// Draws one panel with the x axis `x` (linear, logarithmic or categorical).
fn draw_chart<DB, X>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    plan: &PanelPlan,
    x: X,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError>,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let bounds = plan.placement.bounds;
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(M.x_label_area)
        .y_label_area_size(M.y_label_area)
        .build_cartesian_2d(x, bounds.y.lo..bounds.y.hi)
        .map_err(FigureError::Backend)?;
    debug_assert_eq!(
        chart.plotting_area().dim_in_pixel(),
        (
            width(plan.frame.plot) as u32,
            height(plan.frame.plot) as u32
        ),
        "the planned plot is the one plotters draws"
    );
    draw_mesh(&mut chart, panel)?;
    draw_categories(area, &chart, panel)?;
    draw_bands(&mut chart, panel, bounds)?;
    draw_reference_lines(&mut chart, panel, bounds)?;
    for series in &panel.series {
        draw_series(&mut chart, series, bounds)?;
    }
    let plot = chart.plotting_area().strip_coord_spec();
    let placement = &plan.placement;
    for &(index, rect) in &placement.line_labels {
        draw_line_label(&plot, &panel.horizontal_lines[index].1, rect)?;
    }
    if let (Some((_, rect)), Some(arrangement)) = (placement.legend, &plan.legend) {
        draw_legend(&plot, panel, arrangement, rect)?;
    }
    if let Some(rect) = placement.annotations {
        draw_annotations(&plot, &panel.annotations, rect, plan.annotation_pitch)?;
    }
    Ok(())
}

/// Draws axes, tick labels, axis descriptions and a light grid (with minor lines on a
/// logarithmic axis, whose ticks carry them); a categorical x axis gets no numeric ticks.
fn draw_mesh<'a, DB, X>(chart: &mut Chart<'a, DB, X>, panel: &Panel) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let formatter = |v: &f64| format_tick(*v);
    let x_labels = if panel.x_categories.is_empty() {
        TICKS_PER_AXIS
    } else {
        0
    };
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(x_labels)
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

/// Writes the names of a categorical x axis under their positions, with tick marks.
fn draw_categories<'a, DB, X>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart<'a, DB, X>,
    panel: &Panel,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let base = area.get_base_pixel();
    let y_bottom = chart.y_range().start;
    let style = text_style(M.small_font).pos(Pos::new(HPos::Center, VPos::Top));
    let tick = TEXT_COLOR.stroke_width(M.thin_line);
    for (i, name) in panel.x_categories.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64, y_bottom));
        let (x, y) = (x - base.0, y - base.1);
        area.draw(&PathElement::new(vec![(x, y), (x, y + M.tick_mark)], tick))
            .map_err(FigureError::Backend)?;
        let top = y + M.tick_mark + M.box_padding;
        area.draw(&Text::new(name.as_str(), (x, top), style.clone()))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Shades the panel's bands (clipped to the y range), under everything else.
fn draw_bands<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    panel: &Panel,
    bounds: Bounds,
) -> Result<(), FigureError>
where
    DB: DrawingBackend<ErrorType = BitMapBackendError> + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let clip = |y: f64| y.clamp(bounds.y.lo, bounds.y.hi);
    let shades = panel
        .bands
        .iter()
        .filter(|band| band.y_low.is_finite() && band.y_high.is_finite())
        .map(|band| {
            Rectangle::new(
                [
                    (bounds.x.lo, clip(band.y_low)),
                    (bounds.x.hi, clip(band.y_high)),
                ],
                rgb(band.color).mix(BAND_OPACITY).filled(),
            )
        });
    chart.draw_series(shades).map_err(FigureError::Backend)?;
    Ok(())
}

/// Draws the panel's dashed horizontal and vertical reference lines inside its ranges.
fn draw_reference_lines<'a, DB, X>(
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
    let horizontal = panel
        .horizontal_lines
        .iter()
        .filter(|(y, _)| bounds.y.contains(*y))
        .map(|(y, _)| [(bounds.x.lo, *y), (bounds.x.hi, *y)]);
    let vertical = panel
        .vertical_lines
        .iter()
        .filter(|line| bounds.x.contains(line.x))
        .map(|line| [(line.x, bounds.y.lo), (line.x, bounds.y.hi)]);
    for ends in horizontal.chain(vertical) {
        chart
            .draw_series(DashedLineSeries::new(ends, dash, gap, style))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Writes a reference line's `label` on a white backdrop filling `rect` of the plot.
fn draw_line_label<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    plot: &DrawingArea<DB, Shift>,
    label: &str,
    rect: Rect,
) -> Result<(), FigureError> {
    draw_backdrop(plot, rect, false)?;
    let style = text_style(M.small_font).color(&REFERENCE_COLOR);
    let origin = (rect.x0 + M.box_padding / 2, rect.y0);
    plot.draw(&Text::new(label, origin, style))
        .map_err(FigureError::Backend)
}

/// Draws one series (lines clipped to the plot, markers inside it).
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
    if series.style.has_markers() {
        let markers = bounds.inside(series).into_iter();
        chart
            .draw_series(markers.map(|p| Circle::new(p, M.marker_radius, color.filled())))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Draws the legend of `panel` in `rect` of the plot, laid out by `arrangement`.
fn draw_legend<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    plot: &DrawingArea<DB, Shift>,
    panel: &Panel,
    arrangement: &Arrangement,
    rect: Rect,
) -> Result<(), FigureError> {
    draw_backdrop(plot, rect, true)?;
    let style = text_style(M.small_font);
    let row_height = arrangement.row_height();
    for (index, entry) in legend::entries(panel).iter().enumerate() {
        let (dx, dy) = arrangement.entry_origin(index);
        let (x, y) = (rect.x0 + dx, rect.y0 + dy);
        draw_sample(
            plot,
            entry.sample,
            rgb(entry.color),
            (x, y + row_height / 2),
        )?;
        let text = (x + arrangement.text_offset(), y);
        plot.draw(&Text::new(entry.label, text, style.clone()))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Draws a legend sample with its left end at `origin` (vertically centred on it).
fn draw_sample<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    plot: &DrawingArea<DB, Shift>,
    sample: Sample,
    color: RGBColor,
    (x, y): (i32, i32),
) -> Result<(), FigureError> {
    let w = M.glyph_width;
    let line = color.stroke_width(M.line_width);
    match sample {
        Sample::Series(style) => {
            if style.has_line() {
                let gap = if style == SeriesStyle::Dashed {
                    w / 4
                } else {
                    0
                };
                let half = (w - gap) / 2;
                for (from, to) in [(x, x + half), (x + half + gap, x + w)] {
                    plot.draw(&PathElement::new(vec![(from, y), (to, y)], line))
                        .map_err(FigureError::Backend)?;
                }
            }
            if style.has_markers() {
                plot.draw(&Circle::new(
                    (x + w / 2, y),
                    M.marker_radius,
                    color.filled(),
                ))
                .map_err(FigureError::Backend)?;
            }
            Ok(())
        }
        Sample::Band => {
            let half = M.marker_radius * 2;
            let corners = [(x, y - half), (x + w, y + half)];
            plot.draw(&Rectangle::new(
                corners,
                color.mix(BAND_OPACITY * 2.0).filled(),
            ))
            .map_err(FigureError::Backend)
        }
        Sample::VerticalLine => {
            let (dash, gap) = M.reference_dash;
            let half = dash + gap / 2;
            let style = REFERENCE_COLOR.stroke_width(M.line_width);
            for (from, to) in [(y - half, y - gap / 2), (y + gap / 2, y + half)] {
                plot.draw(&PathElement::new(
                    vec![(x + w / 2, from), (x + w / 2, to)],
                    style,
                ))
                .map_err(FigureError::Backend)?;
            }
            Ok(())
        }
    }
}

/// Writes the annotation lines in a framed box filling `rect` of the plot, `pitch` apart.
fn draw_annotations<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    plot: &DrawingArea<DB, Shift>,
    lines: &[String],
    rect: Rect,
    pitch: i32,
) -> Result<(), FigureError> {
    draw_backdrop(plot, rect, true)?;
    let style = text_style(M.small_font);
    for (row, line) in (0..).zip(lines) {
        let origin = (
            rect.x0 + M.box_padding,
            rect.y0 + M.box_padding + row * pitch,
        );
        plot.draw(&Text::new(line.as_str(), origin, style.clone()))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Fills `rect` with translucent white, with a thin frame if `framed`.
fn draw_backdrop<DB: DrawingBackend<ErrorType = BitMapBackendError>>(
    plot: &DrawingArea<DB, Shift>,
    rect: Rect,
    framed: bool,
) -> Result<(), FigureError> {
    let corners = [(rect.x0, rect.y0), (rect.x1, rect.y1)];
    plot.draw(&Rectangle::new(
        corners,
        WHITE.mix(BACKDROP_OPACITY).filled(),
    ))
    .map_err(FigureError::Backend)?;
    if framed {
        let border = BLACK.mix(0.3).stroke_width(M.thin_line);
        plot.draw(&Rectangle::new(corners, border))
            .map_err(FigureError::Backend)?;
    }
    Ok(())
}

/// Width of a rectangle.
fn width(rect: Rect) -> i32 {
    rect.x1 - rect.x0
}

/// Height of a rectangle.
fn height(rect: Rect) -> i32 {
    rect.y1 - rect.y0
}

/// The figure font at `size` pixels in the text colour.
fn text_style(size: u32) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().color(&TEXT_COLOR)
}

/// plotters' colour for a palette colour.
fn rgb(color: crate::Color) -> RGBColor {
    RGBColor(color.r, color.g, color.b)
}
