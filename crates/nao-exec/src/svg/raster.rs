//! An RGB raster with lines, rectangles and bitmap text, encoded as PNG.

use super::font::{glyph, GLYPH_HEIGHT, GLYPH_WIDTH};

/// An RGB colour.
pub type Rgb = [u8; 3];

/// Where a text's anchor point sits relative to the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the left end.
    Start,
    /// The anchor is the middle.
    Middle,
    /// The anchor is the right end.
    End,
}

/// White RGB pixels, row-major.
pub struct Canvas {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

impl Canvas {
    /// A white canvas.
    pub fn new(width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            pixels: vec![255; width * height * 3],
        }
    }

    fn set(&mut self, x: i64, y: i64, colour: Rgb) {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return;
        }
        let offset = (y as usize * self.width + x as usize) * 3;
        self.pixels[offset..offset + 3].copy_from_slice(&colour);
    }

    /// A one-pixel line (DDA, good enough at plot scale).
    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, colour: Rgb) {
        let n_steps = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0);
        // Plot coordinates are bounded by the canvas; cap anyway so a wild
        // value cannot loop for long.
        let n_steps = n_steps.min(10_000.0) as usize;
        for step in 0..=n_steps {
            let t = step as f64 / n_steps as f64;
            let x = x0 + t * (x1 - x0);
            let y = y0 + t * (y1 - y0);
            self.set(x.round() as i64, y.round() as i64, colour);
        }
    }

    /// A line about three pixels wide.
    pub fn thick_line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, colour: Rgb) {
        for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)] {
            self.line(x0 + dx, y0 + dy, x1 + dx, y1 + dy, colour);
        }
    }

    /// A filled rectangle.
    pub fn fill_rect(&mut self, x: f64, y: f64, width: f64, height: f64, colour: Rgb) {
        let x_start = x.round() as i64;
        let y_start = y.round() as i64;
        let x_end = (x + width).round() as i64;
        let y_end = (y + height).round() as i64;
        for py in y_start..y_end {
            for px in x_start..x_end {
                self.set(px, py, colour);
            }
        }
    }

    /// A dashed rectangle outline, two pixels wide.
    pub fn dashed_rect(&mut self, x: f64, y: f64, width: f64, height: f64, colour: Rgb) {
        let corners = [
            (x, y, x + width, y),
            (x + width, y, x + width, y + height),
            (x + width, y + height, x, y + height),
            (x, y + height, x, y),
        ];
        for (x0, y0, x1, y1) in corners {
            let length = (x1 - x0).hypot(y1 - y0);
            let n_dashes = (length / 13.0).ceil().max(1.0) as usize;
            for dash in 0..n_dashes {
                let t0 = dash as f64 / n_dashes as f64;
                let t1 = (t0 + 8.0 / length).min(1.0);
                let (ax, ay) = (x0 + t0 * (x1 - x0), y0 + t0 * (y1 - y0));
                let (bx, by) = (x0 + t1 * (x1 - x0), y0 + t1 * (y1 - y0));
                self.line(ax, ay, bx, by, colour);
                self.line(ax + 1.0, ay + 1.0, bx + 1.0, by + 1.0, colour);
            }
        }
    }

    /// Text in the 5x7 font, each font pixel `scale` pixels wide, with its
    /// vertical middle at `y`.
    pub fn text(&mut self, x: f64, y: f64, text: &str, scale: usize, anchor: Anchor, colour: Rgb) {
        let advance = (GLYPH_WIDTH + 1) * scale;
        let width = (text.chars().count() * advance) as f64;
        let left = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - 0.5 * width,
            Anchor::End => x - width,
        };
        let top = y - 0.5 * (GLYPH_HEIGHT * scale) as f64;
        for (index, character) in text.chars().enumerate() {
            let glyph_left = left.round() as i64 + (index * advance) as i64;
            self.glyph(
                glyph_left,
                top.round() as i64,
                character,
                scale,
                false,
                colour,
            );
        }
    }

    /// Text running bottom to top (for a y-axis label), centred on (x, y).
    pub fn vertical_text(&mut self, x: f64, y: f64, text: &str, scale: usize, colour: Rgb) {
        let advance = (GLYPH_WIDTH + 1) * scale;
        let height = (text.chars().count() * advance) as f64;
        let bottom = (y + 0.5 * height).round() as i64;
        let left = (x - 0.5 * (GLYPH_HEIGHT * scale) as f64).round() as i64;
        for (index, character) in text.chars().enumerate() {
            let glyph_bottom = bottom - (index * advance) as i64;
            self.glyph(left, glyph_bottom, character, scale, true, colour);
        }
    }

    fn glyph(&mut self, x: i64, y: i64, character: char, scale: usize, rotated: bool, colour: Rgb) {
        let rows = glyph(character);
        for (row_idx, bits) in rows.iter().enumerate() {
            for column_idx in 0..GLYPH_WIDTH {
                if bits & (0x10 >> column_idx) == 0 {
                    continue;
                }
                for sy in 0..scale {
                    for sx in 0..scale {
                        let (px, py) = if rotated {
                            // Turned 90 deg counter-clockwise: glyph rows
                            // become columns, glyph columns run upwards.
                            (
                                x + (row_idx * scale + sy) as i64,
                                y - (column_idx * scale + sx) as i64,
                            )
                        } else {
                            (
                                x + (column_idx * scale + sx) as i64,
                                y + (row_idx * scale + sy) as i64,
                            )
                        };
                        self.set(px, py, colour);
                    }
                }
            }
        }
    }

    /// The canvas as a PNG file, with `title` and `description` in text
    /// chunks.
    pub fn encode_png(
        &self,
        title: &str,
        description: &str,
    ) -> Result<Vec<u8>, png::EncodingError> {
        let mut res = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut res, self.width as u32, self.height as u32);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.add_text_chunk("Title".to_string(), title.to_string())?;
            encoder.add_text_chunk("Description".to_string(), description.to_string())?;
            let mut writer = encoder.write_header()?;
            writer.write_image_data(&self.pixels)?;
        }
        Ok(res)
    }
}
