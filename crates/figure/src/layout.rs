//! Where every part of a figure goes: the crate's plan of each panel (drawn pixels), and
//! the public [`FigureLayout`] in pixels of the written image, with the check that no box
//! covers a plotted point or line.

use ab_glyph::FontRef;

use crate::geometry::Bounds;
use crate::legend::{self, Arrangement, LegendSpacing};
use crate::metrics::{M, count, px};
use crate::placement::{self, Boxes, Placement, Rect, Spacing};
use crate::raster::SUPERSAMPLING;
use crate::text::text_size;
use crate::{Figure, FigureError, LINE_WIDTH_PX, MARKER_RADIUS_PX, Panel};

/// Most legend columns tried.
const MAX_LEGEND_COLUMNS: usize = 3;

/// Empty pixels (of the written image) kept between a box and the drawn data.
const DATA_GAP_PX: i32 = 2;

/// The regions of one panel's cell, in drawn pixels of the whole image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// The cell inside the panel margin.
    pub(crate) inner: Rect,
    /// The chart: the plot with the tick-label areas left of and below it.
    pub(crate) chart: Rect,
    /// The plotted box.
    pub(crate) plot: Rect,
}

impl Frame {
    /// The frame of the panel at `index` of `figure`, whose title is `caption_height` high.
    fn of(figure: &Figure, index: usize, caption_height: i32) -> Self {
        let (width, height) = figure.panel_size_px;
        let columns = figure.columns.max(1);
        let (column, row) = (index % columns, index / columns);
        let scale = |v: u32| i32::try_from(v * SUPERSAMPLING).unwrap_or(i32::MAX);
        let cell = Rect::at(
            scale(width) * count(column),
            scale(figure.title_band_px()) + scale(height) * count(row),
            (scale(width), scale(height)),
        );
        let margin = px(M.panel_margin);
        let inner = Rect {
            x0: cell.x0 + margin,
            y0: cell.y0 + margin,
            x1: cell.x1 - margin,
            y1: cell.y1 - margin,
        };
        let chart = Rect {
            y0: inner.y0 + caption_height,
            ..inner
        };
        let plot = Rect {
            x0: chart.x0 + px(M.y_label_area),
            y1: chart.y1 - px(M.x_label_area),
            ..chart
        };
        Self { inner, chart, plot }
    }
}

/// Everything decided about one panel before it is drawn.
#[derive(Debug, Clone)]
pub(crate) struct PanelPlan {
    /// Its regions.
    pub(crate) frame: Frame,
    /// Its box and the places of its legend, annotations and line labels.
    pub(crate) placement: Placement,
    /// The arrangement of its legend, if it has one.
    pub(crate) legend: Option<Arrangement>,
    /// Height of a line of the annotation box including its gap.
    pub(crate) annotation_pitch: i32,
}

/// The spacing inside a legend.
pub(crate) const LEGEND_SPACING: LegendSpacing = LegendSpacing {
    sample_width: M.glyph_width,
    padding: M.box_padding,
    row_gap: M.line_gap,
    column_gap: 2 * M.box_padding,
};

/// The plan of every panel of `figure`, with text measured in `font`.
///
/// # Errors
/// [`FigureError::InvalidRange`] for an unusable explicit range, [`FigureError::Crowded`]
/// when a panel's legend, annotations and line labels cannot be placed clear of its data.
pub(crate) fn plan(
    figure: &Figure,
    font: &FontRef<'static>,
) -> Result<Vec<PanelPlan>, FigureError> {
    let measure = |size: u32, text: &str| {
        let (w, h) = text_size(font, f64::from(size), text);
        (px(w), px(h))
    };
    figure
        .panels
        .iter()
        .enumerate()
        .map(|(index, panel)| {
            let caption_height = if panel.title.is_empty() {
                0
            } else {
                measure(M.panel_title_font, &panel.title).1 + px(M.panel_margin)
            };
            let frame = Frame::of(figure, index, caption_height);
            plan_panel(panel, frame, &|text| measure(M.small_font, text))
        })
        .collect()
}

/// The plan of one panel in `frame`, text measured by `measure`.
fn plan_panel(
    panel: &Panel,
    frame: Frame,
    measure: &dyn Fn(&str) -> (i32, i32),
) -> Result<PanelPlan, FigureError> {
    let bounds = Bounds::of(panel)?;
    let entries = legend::entries(panel);
    let entry_sizes: Vec<(i32, i32)> = entries.iter().map(|e| measure(e.label)).collect();
    let arrangements: Vec<Arrangement> = if entries.is_empty() {
        Vec::new()
    } else {
        (1..=MAX_LEGEND_COLUMNS.min(entries.len()))
            .map(|columns| Arrangement::new(&entry_sizes, columns, LEGEND_SPACING))
            .collect()
    };
    let line_sizes: Vec<(i32, i32)> = panel.annotations.iter().map(|l| measure(l)).collect();
    let annotation_pitch = line_sizes.iter().map(|s| s.1).max().unwrap_or(0) + M.line_gap;
    let annotations = (!line_sizes.is_empty()).then(|| {
        let width = line_sizes.iter().map(|s| s.0).max().unwrap_or(0);
        (
            width + 2 * M.box_padding,
            annotation_pitch * count(line_sizes.len()) - M.line_gap + 2 * M.box_padding,
        )
    });
    let line_labels = panel
        .horizontal_lines
        .iter()
        .enumerate()
        .filter(|(_, (y, label))| !label.is_empty() && bounds.y.contains(*y))
        .map(|(i, (_, label))| {
            let (w, h) = measure(label);
            (i, (w + M.box_padding, h))
        })
        .collect();
    let boxes = Boxes {
        legend_shapes: arrangements.iter().map(|a| a.size).collect(),
        annotations,
        line_labels,
    };
    let plot = (frame.plot.x1 - frame.plot.x0, frame.plot.y1 - frame.plot.y0);
    let spacing = Spacing {
        clearance: (MARKER_RADIUS_PX as i32 + DATA_GAP_PX) * px(SUPERSAMPLING),
        inset: M.box_inset,
        step: 2 * px(SUPERSAMPLING),
        label_gap: 2 * px(SUPERSAMPLING),
    };
    let placement = placement::place(panel, bounds, plot, &boxes, spacing).ok_or_else(|| {
        FigureError::Crowded {
            panel: panel.title.clone(),
        }
    })?;
    let legend = placement
        .legend
        .map(|(columns, _)| arrangements[columns - 1].clone());
    Ok(PanelPlan {
        frame,
        placement,
        legend,
        annotation_pitch,
    })
}

/// A rectangle in pixels of the written image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelRect {
    /// Left edge.
    pub left: f64,
    /// Top edge.
    pub top: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
}

impl PixelRect {
    /// The rectangle of drawn pixels `rect` offset by `origin`, in written pixels.
    fn of(rect: Rect, origin: (i32, i32)) -> Self {
        let s = f64::from(SUPERSAMPLING);
        Self {
            left: f64::from(origin.0 + rect.x0) / s,
            top: f64::from(origin.1 + rect.y0) / s,
            width: f64::from(rect.x1 - rect.x0) / s,
            height: f64::from(rect.y1 - rect.y0) / s,
        }
    }

    /// Whether the segment `a`–`b`, drawn `half_width` wide on each side, meets the
    /// rectangle (the rectangle grown by `half_width`, Liang–Barsky clipping).
    pub fn meets_segment(&self, a: (f64, f64), b: (f64, f64), half_width: f64) -> bool {
        let (x0, x1) = (self.left - half_width, self.left + self.width + half_width);
        let (y0, y1) = (self.top - half_width, self.top + self.height + half_width);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, a.0 - x0),
            (dx, x1 - a.0),
            (-dy, a.1 - y0),
            (dy, y1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        t0 <= t1
    }
}

/// What a placed box holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxKind {
    /// The legend.
    Legend,
    /// The annotation lines.
    Annotations,
    /// The label of the horizontal line with this index in [`Panel::horizontal_lines`].
    LineLabel(usize),
}

/// A box drawn over a plot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedBox {
    /// What it holds.
    pub kind: BoxKind,
    /// Where it is.
    pub rect: PixelRect,
}

/// Where one panel's plot and boxes are, in pixels of the written image.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayout {
    /// The plotted box.
    pub plot: PixelRect,
    /// The horizontal range drawn.
    pub x_range: (f64, f64),
    /// Whether the horizontal axis is logarithmic.
    pub x_log: bool,
    /// The vertical range drawn: the panel's, extended upwards when its boxes needed room.
    pub y_range: (f64, f64),
    /// The legend, annotation box and line labels.
    pub boxes: Vec<PlacedBox>,
}

impl PanelLayout {
    /// Position in image pixels of the data point `(x, y)` (outside the plot when the point
    /// is outside the ranges); `None` when it cannot be drawn (not finite, or `x <= 0` on a
    /// logarithmic axis).
    pub fn pixel(&self, (x, y): (f64, f64)) -> Option<(f64, f64)> {
        if !x.is_finite() || !y.is_finite() || (self.x_log && x <= 0.0) {
            return None;
        }
        let fx = if self.x_log {
            (x.ln() - self.x_range.0.ln()) / (self.x_range.1.ln() - self.x_range.0.ln())
        } else {
            (x - self.x_range.0) / (self.x_range.1 - self.x_range.0)
        };
        let fy = (y - self.y_range.0) / (self.y_range.1 - self.y_range.0);
        Some((
            self.plot.left + fx * self.plot.width,
            self.plot.top + (1.0 - fy) * self.plot.height,
        ))
    }

    /// Whether the data point lies in the drawn ranges.
    fn in_ranges(&self, (x, y): (f64, f64)) -> bool {
        (self.x_range.0..=self.x_range.1).contains(&x)
            && (self.y_range.0..=self.y_range.1).contains(&y)
    }
}

/// Where every panel's plot and boxes are, in pixels of the written image.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureLayout {
    /// The panels, in the figure's order.
    pub panels: Vec<PanelLayout>,
}

/// A box of a panel that covers a plotted point or line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    /// Index of the panel.
    pub panel: usize,
    /// The box.
    pub kind: BoxKind,
    /// Index of the series in the panel.
    pub series: usize,
    /// Index of the point (the first of the segment, for lines).
    pub point: usize,
}

impl FigureLayout {
    /// The layout of `figure` from its plans.
    pub(crate) fn of(plans: &[PanelPlan]) -> Self {
        let panels = plans
            .iter()
            .map(|plan| {
                let plot = plan.frame.plot;
                let origin = (plot.x0, plot.y0);
                let placement = &plan.placement;
                let legend = placement.legend.map(|(_, rect)| (BoxKind::Legend, rect));
                let annotations = placement.annotations.map(|r| (BoxKind::Annotations, r));
                let labels = placement
                    .line_labels
                    .iter()
                    .map(|&(i, rect)| (BoxKind::LineLabel(i), rect));
                let boxes = legend
                    .into_iter()
                    .chain(annotations)
                    .chain(labels)
                    .map(|(kind, rect)| PlacedBox {
                        kind,
                        rect: PixelRect::of(rect, origin),
                    })
                    .collect();
                let bounds = placement.bounds;
                PanelLayout {
                    plot: PixelRect::of(
                        Rect::at(0, 0, (plot.x1 - plot.x0, plot.y1 - plot.y0)),
                        origin,
                    ),
                    x_range: (bounds.x.lo, bounds.x.hi),
                    x_log: bounds.x.log,
                    y_range: (bounds.y.lo, bounds.y.hi),
                    boxes,
                }
            })
            .collect();
        Self { panels }
    }

    /// Every box of the layout that covers a point or line of `figure` as drawn: markers of
    /// radius [`MARKER_RADIUS_PX`], lines [`LINE_WIDTH_PX`] wide. Empty for every figure
    /// this crate writes.
    pub fn overlaps(&self, figure: &Figure) -> Vec<Overlap> {
        let marker = f64::from(MARKER_RADIUS_PX);
        let half_line = f64::from(LINE_WIDTH_PX) / 2.0;
        let mut found = Vec::new();
        for (p, (layout, panel)) in self.panels.iter().zip(&figure.panels).enumerate() {
            for (s, series) in panel.series.iter().enumerate() {
                let pixels: Vec<Option<(f64, f64)>> =
                    series.points.iter().map(|&q| layout.pixel(q)).collect();
                for placed in &layout.boxes {
                    let covered = (0..series.points.len()).find(|&i| {
                        let marker_hit = series.style.has_markers()
                            && layout.in_ranges(series.points[i])
                            && pixels[i].is_some_and(|q| placed.rect.meets_segment(q, q, marker));
                        let line_hit = series.style.has_line()
                            && matches!(
                                (pixels[i], pixels.get(i + 1).copied().flatten()),
                                (Some(a), Some(b)) if placed.rect.meets_segment(a, b, half_line)
                            );
                        marker_hit || line_hit
                    });
                    if let Some(point) = covered {
                        found.push(Overlap {
                            panel: p,
                            kind: placed.kind,
                            series: s,
                            point,
                        });
                    }
                }
            }
        }
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_meets_a_rectangle_it_crosses_or_grazes() {
        let rect = PixelRect {
            left: 10.0,
            top: 10.0,
            width: 10.0,
            height: 5.0,
        };
        assert!(
            rect.meets_segment((0.0, 12.0), (30.0, 12.0), 0.0),
            "crosses"
        );
        assert!(
            rect.meets_segment((15.0, 12.0), (15.0, 12.0), 0.0),
            "inside"
        );
        assert!(
            !rect.meets_segment((0.0, 9.0), (30.0, 9.0), 0.5),
            "passes above"
        );
        assert!(
            rect.meets_segment((0.0, 9.0), (30.0, 9.0), 1.5),
            "grazes with its width"
        );
        assert!(
            !rect.meets_segment((0.0, 0.0), (9.0, 30.0), 0.0),
            "passes left"
        );
    }
}
