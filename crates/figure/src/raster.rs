//! The pixel buffer a figure is drawn into: drawn at [`SUPERSAMPLING`] times the output
//! size, averaged down (which antialiases lines, markers and text) and written as PNG only
//! when all of it has been drawn, so a failure leaves no half-drawn file behind.

use std::path::Path;

use ab_glyph::FontRef;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::FigureError;
use crate::text::TextBackend;

/// Linear factor between the drawn and the written image.
pub(crate) const SUPERSAMPLING: u32 = 2;

/// Bytes per RGB pixel.
const CHANNELS: usize = 3;

/// The drawing area figures are drawn on.
pub(crate) type Canvas<'a> = DrawingArea<TextBackend<BitMapBackend<'a>>, Shift>;

/// Calls `draw` on a white canvas of `size` × [`SUPERSAMPLING`] pixels with text in `font`,
/// then writes the canvas, scaled down to `size`, to `path` as PNG.
pub(crate) fn render_png(
    path: &Path,
    size: (u32, u32),
    font: &'static FontRef<'static>,
    draw: impl FnOnce(&Canvas<'_>) -> Result<(), FigureError>,
) -> Result<(), FigureError> {
    let drawn_size = (size.0 * SUPERSAMPLING, size.1 * SUPERSAMPLING);
    let mut pixels = vec![u8::MAX; pixel_count(drawn_size) * CHANNELS];
    {
        let backend = TextBackend::new(BitMapBackend::with_buffer(&mut pixels, drawn_size), font);
        let canvas = backend.into_drawing_area();
        draw(&canvas)?;
        canvas.present().map_err(FigureError::Backend)?;
    }
    write_png(path, size, &downsample(&pixels, drawn_size))
}

/// Number of pixels of an image.
fn pixel_count((width, height): (u32, u32)) -> usize {
    width as usize * height as usize
}

/// The RGB image of `size` scaled down by [`SUPERSAMPLING`], each pixel the mean of its
/// block.
fn downsample(pixels: &[u8], size: (u32, u32)) -> Vec<u8> {
    let factor = SUPERSAMPLING as usize;
    let (width, height) = (size.0 as usize, size.1 as usize);
    let (out_width, out_height) = (width / factor, height / factor);
    let mut out = Vec::with_capacity(out_width * out_height * CHANNELS);
    for row in 0..out_height {
        for column in 0..out_width {
            for channel in 0..CHANNELS {
                let sum: usize = (0..factor * factor)
                    .map(|k| {
                        let (y, x) = (row * factor + k / factor, column * factor + k % factor);
                        usize::from(pixels[(y * width + x) * CHANNELS + channel])
                    })
                    .sum();
                out.push(((sum + factor * factor / 2) / (factor * factor)) as u8);
            }
        }
    }
    out
}

/// Writes RGB `pixels` of the given size to `path` as PNG.
fn write_png(path: &Path, size: (u32, u32), pixels: &[u8]) -> Result<(), FigureError> {
    let is_png = path
        .extension()
        .is_some_and(|ext| ext.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(FigureError::NotPng {
            path: path.to_path_buf(),
        });
    }
    // Reports a missing directory or a permission problem with the plain I/O error.
    std::fs::File::create(path).map_err(|source| FigureError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    let encode_error = |source| FigureError::Encode {
        path: path.to_path_buf(),
        source,
    };
    let mut backend = BitMapBackend::new(path, size);
    backend
        .blit_bitmap((0, 0), size, pixels)
        .map_err(encode_error)?;
    backend.present().map_err(encode_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_averages_blocks() {
        let factor = SUPERSAMPLING as usize;
        let side = 2 * factor;
        // Left half black, right half white.
        let pixels: Vec<u8> = (0..side * side)
            .flat_map(|i| [if i % side < factor { 0 } else { 255 }; CHANNELS])
            .collect();
        let out = downsample(&pixels, (side as u32, side as u32));
        assert_eq!(out, [0, 0, 0, 255, 255, 255, 0, 0, 0, 255, 255, 255]);
    }
}
