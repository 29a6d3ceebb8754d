//! A drawing backend wrapper that lays out and rasterises text itself.
//!
//! plotters 0.3.7 draws `ab_glyph` text with each glyph's bounding box at the pen position,
//! dropping the glyph's left side bearing, so narrow letters crowd their neighbours ("cl"
//! reads as "d"). [`TextBackend`] passes all drawing to the wrapped backend except text,
//! which it places by the font's advances, kerning and bearings.

use ab_glyph::{Font, FontRef, Glyph, PxScale, ScaleFont, point};
use plotters_backend::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// `inner` with text drawn in `font`.
pub(crate) struct TextBackend<B> {
    /// The backend everything is drawn on.
    inner: B,
    /// The font of all text.
    font: &'static FontRef<'static>,
}

impl<B> TextBackend<B> {
    /// Wraps `inner`, drawing text in `font`.
    pub(crate) fn new(inner: B, font: &'static FontRef<'static>) -> Self {
        Self { inner, font }
    }
}

/// The size in whole pixels of `text` on one line in `font` at `size` pixels per em, as
/// [`TextBackend`] draws it.
pub(crate) fn text_size(font: &FontRef<'_>, size: f64, text: &str) -> (u32, u32) {
    Line::new(font, size, text).size_px()
}

/// A line of text laid out at the origin: top of the line at y = 0, baseline at the ascent.
struct Line {
    /// The positioned glyphs.
    glyphs: Vec<Glyph>,
    /// Advance width of the line.
    width: f32,
    /// Ascent minus descent.
    height: f32,
}

impl Line {
    /// `text` laid out in `font` at `size` pixels per em (plotters' font size).
    fn new(font: &FontRef<'_>, size: f64, text: &str) -> Self {
        let scale = PxScale::from(size as f32);
        let scaled = font.as_scaled(scale);
        let mut glyphs = Vec::with_capacity(text.len());
        let mut caret = 0.0;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(previous) = previous {
                caret += scaled.kern(previous, id);
            }
            glyphs.push(id.with_scale_and_position(scale, point(caret, scaled.ascent())));
            caret += scaled.h_advance(id);
            previous = Some(id);
        }
        Self {
            glyphs,
            width: caret,
            height: scaled.ascent() - scaled.descent(),
        }
    }

    /// Size of the line's box in whole pixels.
    fn size_px(&self) -> (u32, u32) {
        (self.width.ceil() as u32, self.height.ceil() as u32)
    }

    /// Offset of the line's top-left corner from the anchor point.
    fn anchor_offset(&self, anchor: Pos) -> (i32, i32) {
        let (width, height) = (self.width.round() as i32, self.height.round() as i32);
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => -width / 2,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        (dx, dy)
    }

    /// The covered pixels `(x, y, coverage)` relative to the line's top-left corner.
    fn coverage(&self, font: &FontRef<'_>) -> Vec<(i32, i32, f32)> {
        let mut pixels = Vec::new();
        for glyph in &self.glyphs {
            if let Some(outline) = font.outline_glyph(glyph.clone()) {
                let bounds = outline.px_bounds();
                let (x0, y0) = (bounds.min.x as i32, bounds.min.y as i32);
                outline.draw(|x, y, c| pixels.push((x0 + x as i32, y0 + y as i32, c)));
            }
        }
        pixels
    }
}

impl<B: DrawingBackend> DrawingBackend for TextBackend<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let line = Line::new(self.font, style.size(), text);
        let (dx, dy) = line.anchor_offset(style.anchor());
        let transform = style.transform();
        for (x, y, coverage) in line.coverage(self.font) {
            let (x, y) = transform.transform(x + dx, y + dy);
            let shade = color.mix(f64::from(coverage.min(1.0)));
            self.inner.draw_pixel((pos.0 + x, pos.1 + y), shade)?;
        }
        Ok(())
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok(Line::new(self.font, style.size(), text).size_px())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::figure_font;

    #[test]
    fn glyphs_keep_their_left_side_bearing() {
        let font = figure_font().unwrap();
        let ink_left = Line::new(font, 40.0, "l")
            .coverage(font)
            .iter()
            .map(|p| p.0)
            .min();
        assert!(ink_left.unwrap() >= 1, "'l' starts at the pen position");
    }

    #[test]
    fn anchors_offset_the_box() {
        let font = figure_font().unwrap();
        let line = Line::new(font, 20.0, "Force");
        let (width, height) = line.size_px();
        assert!(width > 20 && height >= 20);
        let centre = line.anchor_offset(Pos::new(HPos::Center, VPos::Center));
        let corner = line.anchor_offset(Pos::new(HPos::Right, VPos::Bottom));
        assert!(corner.0 < centre.0 && centre.0 < 0 && corner.1 < centre.1 && centre.1 < 0);
    }
}
