//! The sizes of a figure's elements: as written, and as drawn at [`SUPERSAMPLING`] times
//! that size.

use crate::raster::SUPERSAMPLING;
use crate::{LINE_WIDTH_PX, MARKER_RADIUS_PX};

/// Sizes of the figure's elements, in pixels.
pub(crate) struct Metrics {
    /// Font size of the figure title.
    pub(crate) title_font: u32,
    /// Font size of a panel title.
    pub(crate) panel_title_font: u32,
    /// Font size of the axis descriptions.
    pub(crate) axis_desc_font: u32,
    /// Font size of tick labels, legend, annotations and reference-line labels.
    pub(crate) small_font: u32,
    /// Margin around each panel's chart.
    pub(crate) panel_margin: u32,
    /// Height of the area under the plot for tick labels and the x description.
    pub(crate) x_label_area: u32,
    /// Width of the area left of the plot for tick labels and the y description.
    pub(crate) y_label_area: u32,
    /// Stroke width of axes, grid and frames.
    pub(crate) thin_line: u32,
    /// Stroke width of series lines.
    pub(crate) line_width: u32,
    /// Length of the tick marks.
    pub(crate) tick_mark: i32,
    /// Radius of series markers.
    pub(crate) marker_radius: i32,
    /// Dash length and gap of dashed series.
    pub(crate) dash: (i32, i32),
    /// Dash length and gap of horizontal reference lines.
    pub(crate) reference_dash: (i32, i32),
    /// Width of a legend glyph.
    pub(crate) glyph_width: i32,
    /// Padding inside the annotation and label boxes.
    pub(crate) box_padding: i32,
    /// Distance of the annotation box from the plot's edges.
    pub(crate) box_inset: i32,
    /// Vertical gap between annotation lines.
    pub(crate) line_gap: i32,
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
    line_width: LINE_WIDTH_PX,
    tick_mark: 4,
    marker_radius: MARKER_RADIUS_PX as i32,
    dash: (8, 5),
    reference_dash: (6, 4),
    glyph_width: 24,
    box_padding: 5,
    box_inset: 10,
    line_gap: 3,
};

/// The sizes drawn.
pub(crate) const M: Metrics = OUTPUT.scaled(SUPERSAMPLING);

/// A pixel length as a coordinate (saturating).
pub(crate) fn px(length: u32) -> i32 {
    i32::try_from(length).unwrap_or(i32::MAX)
}

/// A count as a pixel multiplier (saturating).
pub(crate) fn count(n: usize) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}
