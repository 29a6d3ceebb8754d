//! A panel's legend: its entries (labelled series, bands and vertical lines) and their
//! arrangement in one or more columns.

use crate::metrics::count;
use crate::{Color, Panel, SeriesStyle};

/// How a legend entry's sample is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sample {
    /// A short piece of the series in its style.
    Series(SeriesStyle),
    /// A filled square in the band's shade.
    Band,
    /// A short dashed vertical line.
    VerticalLine,
}

/// One entry of a legend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Entry<'p> {
    /// The text.
    pub(crate) label: &'p str,
    /// The sample beside it.
    pub(crate) sample: Sample,
    /// The sample's colour (unused for vertical lines, drawn in the reference colour).
    pub(crate) color: Color,
}

/// The legend entries of `panel`: its labelled series, then bands, then vertical lines.
pub(crate) fn entries(panel: &Panel) -> Vec<Entry<'_>> {
    let series = panel.series.iter().map(|s| Entry {
        label: &s.label,
        sample: Sample::Series(s.style),
        color: s.color,
    });
    let bands = panel.bands.iter().map(|b| Entry {
        label: &b.label,
        sample: Sample::Band,
        color: b.color,
    });
    let lines = panel.vertical_lines.iter().map(|l| Entry {
        label: &l.label,
        sample: Sample::VerticalLine,
        color: Color::rgb(0, 0, 0),
    });
    series
        .chain(bands)
        .chain(lines)
        .filter(|e| !e.label.is_empty())
        .collect()
}

/// Spacing inside a legend box, in drawn pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct LegendSpacing {
    /// Width of an entry's sample.
    pub(crate) sample_width: i32,
    /// Padding inside the frame, and between a sample and its text.
    pub(crate) padding: i32,
    /// Vertical gap between rows.
    pub(crate) row_gap: i32,
    /// Horizontal gap between columns.
    pub(crate) column_gap: i32,
}

/// The arrangement of a legend's entries in columns, filled column by column.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Arrangement {
    /// Rows per column.
    rows: usize,
    /// Left edge of each column, from the box's left edge.
    column_left: Vec<i32>,
    /// Height of a row including its gap.
    row_pitch: i32,
    /// Width and height of the box.
    pub(crate) size: (i32, i32),
    /// The spacing it was made with.
    spacing: LegendSpacing,
}

impl Arrangement {
    /// `text_sizes` (one per entry, at least one) arranged in `columns` columns.
    pub(crate) fn new(text_sizes: &[(i32, i32)], columns: usize, spacing: LegendSpacing) -> Self {
        let columns = columns.clamp(1, text_sizes.len().max(1));
        let rows = text_sizes.len().div_ceil(columns).max(1);
        let text_height = text_sizes.iter().map(|s| s.1).max().unwrap_or(0);
        let row_pitch = text_height + spacing.row_gap;
        let mut column_left = Vec::with_capacity(columns);
        let mut x = spacing.padding;
        for column in text_sizes.chunks(rows) {
            column_left.push(x);
            let text_width = column.iter().map(|s| s.0).max().unwrap_or(0);
            x += spacing.sample_width + spacing.padding + text_width + spacing.column_gap;
        }
        let width = x - spacing.column_gap + spacing.padding;
        let height = 2 * spacing.padding + count(rows) * row_pitch - spacing.row_gap;
        Self {
            rows,
            column_left,
            row_pitch,
            size: (width, height),
            spacing,
        }
    }

    /// Top-left corner of entry `index`'s sample column, from the box's top-left corner;
    /// its text starts [`Arrangement::text_offset`] to the right.
    pub(crate) fn entry_origin(&self, index: usize) -> (i32, i32) {
        let (column, row) = (index / self.rows, index % self.rows);
        (
            self.column_left[column.min(self.column_left.len() - 1)],
            self.spacing.padding + count(row) * self.row_pitch,
        )
    }

    /// Height of a row's text.
    pub(crate) fn row_height(&self) -> i32 {
        self.row_pitch - self.spacing.row_gap
    }

    /// Distance from an entry's origin to its text.
    pub(crate) fn text_offset(&self) -> i32 {
        self.spacing.sample_width + self.spacing.padding
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Band, Series, VerticalLine};

    const SPACING: LegendSpacing = LegendSpacing {
        sample_width: 20,
        padding: 4,
        row_gap: 2,
        column_gap: 10,
    };

    #[test]
    fn entries_skip_empty_labels_and_list_bands_and_lines() {
        let black = Color::rgb(0, 0, 0);
        let panel = Panel {
            series: vec![
                Series::new("model", vec![], SeriesStyle::Line, black),
                Series::new("", vec![], SeriesStyle::Line, black),
            ],
            bands: vec![Band {
                label: "mean ± SD".into(),
                y_low: 1.0,
                y_high: 2.0,
                color: black,
            }],
            vertical_lines: vec![VerticalLine {
                x: 0.1,
                label: "onset".into(),
            }],
            ..Panel::default()
        };
        let labels: Vec<&str> = entries(&panel).iter().map(|e| e.label).collect();
        assert_eq!(labels, ["model", "mean ± SD", "onset"]);
    }

    #[test]
    fn one_column_stacks_rows_and_two_columns_halve_the_height() {
        let sizes = [(30, 10), (50, 10), (40, 10)];
        let one = Arrangement::new(&sizes, 1, SPACING);
        // 4 + 20 + 4 + 50 + 4 wide; 4 + 3 × 12 − 2 + 4 high.
        assert_eq!(one.size, (82, 42));
        assert_eq!(one.entry_origin(2), (4, 28));
        let two = Arrangement::new(&sizes, 2, SPACING);
        // Columns of (30, 50) and (40): 4 + (20 + 4 + 50) + 10 + (20 + 4 + 40) + 4.
        assert_eq!(two.size, (156, 30));
        assert_eq!(two.entry_origin(2), (88, 4));
        assert_eq!(two.text_offset(), 24);
    }
}
