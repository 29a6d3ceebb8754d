//! Where a panel's legend, annotation box and reference-line labels go, found by measuring
//! the plotted data in pixels: each box is put where it keeps a clearance from every drawn
//! point and line, preferably in a corner, and when there is no such place the vertical
//! range is extended upwards until there is.
//!
//! The data are rasterised into an occupancy grid of the plot (one cell per drawn pixel);
//! a summed-area table of the grid answers "is this rectangle empty" in constant time, so
//! every position of a box on a fine grid can be tried.

use crate::Panel;
use crate::geometry::Bounds;

/// Headroom added per attempt when the boxes do not fit, as a fraction of the span.
const HEADROOM_STEP: f64 = 0.1;

/// Most headroom steps tried (the span at most doubled).
const MAX_HEADROOM_STEPS: u32 = 10;

/// A rectangle of pixels `x0..x1` × `y0..y1` (y downwards) in a plot's own coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rect {
    /// Left edge.
    pub(crate) x0: i32,
    /// Top edge.
    pub(crate) y0: i32,
    /// Right edge (exclusive).
    pub(crate) x1: i32,
    /// Bottom edge (exclusive).
    pub(crate) y1: i32,
}

impl Rect {
    /// The rectangle of `size` with its top-left corner at `(x, y)`.
    pub(crate) fn at(x: i32, y: i32, size: (i32, i32)) -> Self {
        Self {
            x0: x,
            y0: y,
            x1: x + size.0,
            y1: y + size.1,
        }
    }

    /// The rectangle grown by `by` pixels on every side.
    fn expanded(self, by: i32) -> Self {
        Self {
            x0: self.x0 - by,
            y0: self.y0 - by,
            x1: self.x1 + by,
            y1: self.y1 + by,
        }
    }

    /// Whether the two rectangles share a pixel.
    fn intersects(self, other: Self) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

/// Distances the placement keeps, in drawn pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spacing {
    /// Empty pixels between a box and any drawn data pixel (covers line and marker widths).
    pub(crate) clearance: i32,
    /// Distance of a box from the plot's edges.
    pub(crate) inset: i32,
    /// Spacing of the positions tried.
    pub(crate) step: i32,
    /// Distance of a line label from its line.
    pub(crate) label_gap: i32,
}

/// What has to be placed in one panel, sizes in drawn pixels.
#[derive(Debug, Clone, Default)]
pub(crate) struct Boxes {
    /// The legend's size laid out in 1, 2, … columns, fewest first (empty: no legend).
    pub(crate) legend_shapes: Vec<(i32, i32)>,
    /// The annotation box's size, if there are annotations.
    pub(crate) annotations: Option<(i32, i32)>,
    /// The labelled horizontal lines: index into [`Panel::horizontal_lines`], label size.
    pub(crate) line_labels: Vec<(usize, (i32, i32))>,
}

/// Where everything of a panel goes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Placement {
    /// The panel's box, its vertical range possibly extended upwards.
    pub(crate) bounds: Bounds,
    /// The legend's column count and rectangle.
    pub(crate) legend: Option<(usize, Rect)>,
    /// The annotation box.
    pub(crate) annotations: Option<Rect>,
    /// Each labelled line's index and label rectangle.
    pub(crate) line_labels: Vec<(usize, Rect)>,
}

/// The placement of `boxes` in a plot of `plot` pixels showing `panel` in `bounds`, or
/// `None` when they do not fit clear of the data even with the range doubled.
pub(crate) fn place(
    panel: &Panel,
    bounds: Bounds,
    plot: (i32, i32),
    boxes: &Boxes,
    spacing: Spacing,
) -> Option<Placement> {
    (0..=MAX_HEADROOM_STEPS).find_map(|step| {
        let bounds = bounds.with_headroom(f64::from(step) * HEADROOM_STEP);
        let grids = Grids::of(panel, bounds, plot);
        let shapes: Vec<Option<(usize, (i32, i32))>> = if boxes.legend_shapes.is_empty() {
            vec![None]
        } else {
            boxes
                .legend_shapes
                .iter()
                .enumerate()
                .map(|(i, shape)| Some((i + 1, *shape)))
                .collect()
        };
        shapes
            .into_iter()
            .find_map(|legend| place_with(panel, bounds, &grids, legend, boxes, spacing))
    })
}

/// The placement with the legend in `legend`'s shape on these grids, if everything fits.
fn place_with(
    panel: &Panel,
    bounds: Bounds,
    grids: &Grids,
    legend: Option<(usize, (i32, i32))>,
    boxes: &Boxes,
    spacing: Spacing,
) -> Option<Placement> {
    let mut taken: Vec<Rect> = Vec::new();
    // Clear of the data and of the boxes already placed; of the reference lines too, except
    // for a line's own label, which sits beside it.
    let free = |r: Rect, taken: &[Rect], avoid_references: bool| {
        let around = r.expanded(spacing.clearance);
        grids.data.is_empty(around)
            && (!avoid_references || grids.references.is_empty(around))
            && !taken.iter().any(|t| t.intersects(around))
    };
    let mut in_a_corner = |size: (i32, i32)| {
        let rect = corner_spot(size, grids.size, spacing, |r| free(r, &taken, true))?;
        taken.push(rect);
        Some(rect)
    };
    let legend = match legend {
        Some((columns, size)) => Some((columns, in_a_corner(size)?)),
        None => None,
    };
    let annotations = match boxes.annotations {
        Some(size) => Some(in_a_corner(size)?),
        None => None,
    };
    let mut line_labels = Vec::new();
    for &(index, size) in &boxes.line_labels {
        let y = grids.pixel_y(bounds, panel.horizontal_lines[index].0);
        let rect = line_spot(size, y, grids.size, spacing, |r| free(r, &taken, false))?;
        taken.push(rect);
        line_labels.push((index, rect));
    }
    Some(Placement {
        bounds,
        legend,
        annotations,
        line_labels,
    })
}

/// The free position of a box of `size` nearest to a corner of the plot (ties: upper right,
/// upper left, lower right, lower left), on a grid of `spacing.step` pixels.
fn corner_spot(
    size: (i32, i32),
    plot: (i32, i32),
    spacing: Spacing,
    free: impl Fn(Rect) -> bool,
) -> Option<Rect> {
    let (x_min, x_max) = (spacing.inset, plot.0 - size.0 - spacing.inset);
    let (y_min, y_max) = (spacing.inset, plot.1 - size.1 - spacing.inset);
    if x_max < x_min || y_max < y_min {
        return None;
    }
    let corners = [
        (x_max, y_min),
        (x_min, y_min),
        (x_max, y_max),
        (x_min, y_max),
    ];
    let cost = |x: i32, y: i32| {
        (0..)
            .zip(corners)
            .map(|(k, (cx, cy))| (i64::from((x - cx).abs() + (y - cy).abs()) << 2) + k)
            .min()
            .unwrap_or(i64::MAX)
    };
    let mut best: Option<(i64, Rect)> = None;
    for y in positions(y_min, y_max, spacing.step) {
        for x in positions(x_min, x_max, spacing.step) {
            let c = cost(x, y);
            if best.is_some_and(|(b, _)| b <= c) {
                continue;
            }
            let rect = Rect::at(x, y, size);
            if free(rect) {
                best = Some((c, rect));
            }
        }
    }
    best.map(|(_, rect)| rect)
}

/// The free position of a line label of `size` beside the line at pixel row `line_y`:
/// above it if possible, as far right as possible.
fn line_spot(
    size: (i32, i32),
    line_y: i32,
    plot: (i32, i32),
    spacing: Spacing,
    free: impl Fn(Rect) -> bool,
) -> Option<Rect> {
    let (x_min, x_max) = (spacing.inset, plot.0 - size.0 - spacing.inset);
    if x_max < x_min {
        return None;
    }
    let above = line_y - spacing.label_gap - size.1;
    let below = line_y + spacing.label_gap + 1;
    let xs: Vec<i32> = positions(x_min, x_max, spacing.step).collect();
    [above, below]
        .into_iter()
        .filter(|&y| y >= 0 && y + size.1 <= plot.1)
        .find_map(|y| {
            xs.iter()
                .rev()
                .map(|&x| Rect::at(x, y, size))
                .find(|&r| free(r))
        })
}

/// `lo, lo + step, …` up to `hi`, and `hi` itself.
fn positions(lo: i32, hi: i32, step: i32) -> impl Iterator<Item = i32> {
    let step = usize::try_from(step.max(1)).unwrap_or(1);
    (lo..hi).step_by(step).chain(std::iter::once(hi))
}

/// The occupancy of a plot: its data, and its reference lines.
struct Grids {
    /// Size of the plot in pixels.
    size: (i32, i32),
    /// Pixels drawn by the series.
    data: Occupancy,
    /// Pixels drawn by the horizontal and vertical reference lines.
    references: Occupancy,
}

impl Grids {
    /// The grids of `panel` drawn in `bounds` on a plot of `size` pixels.
    fn of(panel: &Panel, bounds: Bounds, size: (i32, i32)) -> Self {
        let mut data = Grid::new(size);
        for series in &panel.series {
            if series.style.has_line() {
                for run in bounds.clipped_runs(&series.points) {
                    for pair in run.windows(2) {
                        data.mark_segment(
                            pixel(bounds, size, pair[0]),
                            pixel(bounds, size, pair[1]),
                        );
                    }
                }
            }
            if series.style.has_markers() {
                for p in bounds.inside(series) {
                    let (x, y) = pixel(bounds, size, p);
                    data.mark_segment((x, y), (x, y));
                }
            }
        }
        let mut references = Grid::new(size);
        for &(y, _) in &panel.horizontal_lines {
            if bounds.y.contains(y) {
                let py = pixel(bounds, size, (bounds.x.lo, y)).1;
                references.mark_segment((0.0, py), (f64::from(size.0 - 1), py));
            }
        }
        for line in &panel.vertical_lines {
            if bounds.x.contains(line.x) {
                let px = pixel(bounds, size, (line.x, bounds.y.lo)).0;
                references.mark_segment((px, 0.0), (px, f64::from(size.1 - 1)));
            }
        }
        Self {
            size,
            data: data.occupancy(),
            references: references.occupancy(),
        }
    }

    /// The pixel row of `y` in `bounds`.
    fn pixel_y(&self, bounds: Bounds, y: f64) -> i32 {
        pixel(bounds, self.size, (bounds.x.lo, y)).1.round() as i32
    }
}

/// Position in plot pixels of the data point `(x, y)` in `bounds` on a plot of `size`
/// pixels: the first and last pixel column and row at the ends of the ranges, y downwards.
pub(crate) fn pixel(bounds: Bounds, size: (i32, i32), (x, y): (f64, f64)) -> (f64, f64) {
    (
        bounds.x.fraction(x) * f64::from(size.0 - 1),
        (1.0 - bounds.y.fraction(y)) * f64::from(size.1 - 1),
    )
}

/// Pixels marked as drawn.
struct Grid {
    /// Width and height in pixels.
    size: (i32, i32),
    /// Row-major, `true` where something is drawn.
    cells: Vec<bool>,
}

impl Grid {
    /// An empty grid.
    fn new(size: (i32, i32)) -> Self {
        let count = usize::try_from(size.0.max(0) * size.1.max(0)).unwrap_or(0);
        Self {
            size,
            cells: vec![false; count],
        }
    }

    /// Marks the pixels the segment `a`–`b` passes through (sampled every half pixel).
    fn mark_segment(&mut self, a: (f64, f64), b: (f64, f64)) {
        let length = (b.0 - a.0).abs().max((b.1 - a.1).abs());
        let samples = (2.0 * length).ceil().clamp(1.0, 1e7) as u32;
        for i in 0..=samples {
            let t = f64::from(i) / f64::from(samples);
            let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            let (x, y) = (x.round() as i32, y.round() as i32);
            if (0..self.size.0).contains(&x) && (0..self.size.1).contains(&y) {
                self.cells[(y * self.size.0 + x) as usize] = true;
            }
        }
    }

    /// The grid's summed-area table.
    fn occupancy(&self) -> Occupancy {
        let (w, h) = (self.size.0.max(0) as usize, self.size.1.max(0) as usize);
        let mut sums = vec![0_u32; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut row = 0_u32;
            for x in 0..w {
                row += u32::from(self.cells[y * w + x]);
                sums[(y + 1) * (w + 1) + x + 1] = sums[y * (w + 1) + x + 1] + row;
            }
        }
        Occupancy {
            size: self.size,
            sums,
        }
    }
}

/// A summed-area table of a [`Grid`]: how many drawn pixels a rectangle holds.
struct Occupancy {
    /// Width and height in pixels.
    size: (i32, i32),
    /// `sums[y * (w + 1) + x]`: drawn pixels above and left of `(x, y)`.
    sums: Vec<u32>,
}

impl Occupancy {
    /// Whether no drawn pixel lies in `rect` (clipped to the grid).
    fn is_empty(&self, rect: Rect) -> bool {
        let clamp_x = |x: i32| x.clamp(0, self.size.0) as usize;
        let clamp_y = |y: i32| y.clamp(0, self.size.1) as usize;
        let (x0, x1, y0, y1) = (
            clamp_x(rect.x0),
            clamp_x(rect.x1),
            clamp_y(rect.y0),
            clamp_y(rect.y1),
        );
        if x0 >= x1 || y0 >= y1 {
            return true;
        }
        let w = self.size.0 as usize + 1;
        let at = |x: usize, y: usize| self.sums[y * w + x];
        at(x1, y1) + at(x0, y0) == at(x0, y1) + at(x1, y0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Axis;
    use crate::{Color, Series, SeriesStyle};

    const SPACING: Spacing = Spacing {
        clearance: 4,
        inset: 6,
        step: 2,
        label_gap: 2,
    };

    fn unit_bounds() -> Bounds {
        let axis = Axis {
            lo: 0.0,
            hi: 1.0,
            log: false,
        };
        Bounds { x: axis, y: axis }
    }

    fn panel_with(points: Vec<(f64, f64)>, style: SeriesStyle) -> Panel {
        Panel {
            series: vec![Series::new("s", points, style, Color::rgb(0, 0, 0))],
            ..Panel::default()
        }
    }

    #[test]
    fn summed_area_table_counts_marked_pixels() {
        let mut grid = Grid::new((10, 8));
        grid.mark_segment((2.0, 3.0), (2.0, 3.0));
        grid.mark_segment((7.0, 0.0), (7.0, 7.0));
        let occupancy = grid.occupancy();
        assert!(!occupancy.is_empty(Rect::at(2, 3, (1, 1))));
        assert!(occupancy.is_empty(Rect::at(3, 0, (4, 8))));
        assert!(!occupancy.is_empty(Rect::at(3, 0, (5, 1))));
        assert!(occupancy.is_empty(Rect::at(-5, -5, (5, 5))));
    }

    #[test]
    fn the_box_goes_to_the_upper_right_of_an_empty_plot() {
        let panel = panel_with(vec![], SeriesStyle::Line);
        let boxes = Boxes {
            legend_shapes: vec![(20, 10)],
            ..Boxes::default()
        };
        let placement = place(&panel, unit_bounds(), (100, 80), &boxes, SPACING).unwrap();
        assert_eq!(placement.legend, Some((1, Rect::at(74, 6, (20, 10)))));
        assert_eq!(placement.bounds, unit_bounds());
    }

    #[test]
    fn a_full_top_right_moves_the_box_to_the_next_free_corner() {
        // A diagonal from the lower left to the upper right leaves the upper left empty.
        let panel = panel_with(vec![(0.0, 0.0), (1.0, 1.0)], SeriesStyle::Line);
        let boxes = Boxes {
            legend_shapes: vec![(20, 10)],
            ..Boxes::default()
        };
        let placement = place(&panel, unit_bounds(), (100, 100), &boxes, SPACING).unwrap();
        assert_eq!(placement.legend, Some((1, Rect::at(6, 6, (20, 10)))));
    }

    #[test]
    fn data_everywhere_extends_the_range_upwards() {
        // A zigzag over the whole plot: only headroom makes room.
        let zigzag = (0..=40)
            .map(|i| (f64::from(i) / 40.0, f64::from(i % 2)))
            .collect();
        let panel = panel_with(zigzag, SeriesStyle::Line);
        let boxes = Boxes {
            legend_shapes: vec![(30, 12)],
            annotations: Some((30, 12)),
            ..Boxes::default()
        };
        let placement = place(&panel, unit_bounds(), (200, 100), &boxes, SPACING).unwrap();
        assert!(placement.bounds.y.hi > 1.0);
        let top = pixel(placement.bounds, (200, 100), (0.0, 1.0)).1;
        for rect in [placement.legend.unwrap().1, placement.annotations.unwrap()] {
            assert!(
                f64::from(rect.y1 + SPACING.clearance) <= top,
                "{rect:?} above {top}"
            );
        }
    }

    #[test]
    fn a_box_larger_than_the_plot_does_not_fit() {
        let panel = panel_with(vec![], SeriesStyle::Line);
        let boxes = Boxes {
            legend_shapes: vec![(120, 10)],
            ..Boxes::default()
        };
        assert_eq!(
            place(&panel, unit_bounds(), (100, 80), &boxes, SPACING),
            None
        );
    }

    #[test]
    fn a_line_label_sits_above_the_right_end_unless_data_are_there() {
        let mut panel = panel_with(vec![(0.9, 0.55), (0.95, 0.56)], SeriesStyle::Markers);
        panel.horizontal_lines = vec![(0.5, "limit".into()), (0.2, "other".into())];
        let boxes = Boxes {
            line_labels: vec![(0, (20, 8)), (1, (20, 8))],
            ..Boxes::default()
        };
        let placement = place(&panel, unit_bounds(), (101, 101), &boxes, SPACING).unwrap();
        let (limit, other) = (placement.line_labels[0].1, placement.line_labels[1].1);
        assert_eq!(
            other,
            Rect::at(75, 80 - 2 - 8, (20, 8)),
            "above the right end"
        );
        assert!(
            limit.x1 + SPACING.clearance <= 90,
            "{limit:?} left of the markers"
        );
        assert_eq!(limit.y1, 50 - 2);
    }
}
