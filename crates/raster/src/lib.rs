//! A small raster canvas for figures: antialiased lines, discs and polygons, bitmap text, and PNG
//! encoding. Colours are 8-bit sRGB; blending happens in sRGB space, which is what figure viewers
//! expect (rendered images, which must average linear radiance, do not go through here).
#![forbid(unsafe_code)]

use font8x8::legacy::BASIC_LEGACY;

/// An 8-bit sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub const WHITE: Rgb = Rgb(255, 255, 255);
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    pub const GREY: Rgb = Rgb(128, 128, 128);
    pub const LIGHT_GREY: Rgb = Rgb(220, 220, 220);

    /// From `#rrggbb`.
    pub fn hex(s: &str) -> Rgb {
        let v = u32::from_str_radix(s.trim_start_matches('#'), 16).unwrap_or(0);
        Rgb((v >> 16) as u8, (v >> 8) as u8, v as u8)
    }
}

/// An RGB image under construction.
#[derive(Clone, Debug)]
pub struct Canvas {
    width: usize,
    height: usize,
    data: Vec<u8>,
}

impl Canvas {
    pub fn new(width: usize, height: usize, background: Rgb) -> Canvas {
        let mut data = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            data.extend([background.0, background.1, background.2]);
        }
        Canvas { width, height, data }
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels, row by row from the top, 3 bytes each.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// A canvas from RGB bytes (`width × height × 3`).
    pub fn from_rgb(width: usize, height: usize, data: Vec<u8>) -> Canvas {
        assert_eq!(data.len(), width * height * 3, "RGB data of the wrong size");
        Canvas { width, height, data }
    }

    pub fn get(&self, x: usize, y: usize) -> Rgb {
        let i = 3 * (y * self.width + x);
        Rgb(self.data[i], self.data[i + 1], self.data[i + 2])
    }

    /// Blends `colour` with coverage `alpha ∈ [0, 1]` into pixel `(x, y)`, if it is on the canvas.
    pub fn blend(&mut self, x: i64, y: i64, colour: Rgb, alpha: f64) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 || alpha <= 0.0 {
            return;
        }
        let a = alpha.min(1.0);
        let i = 3 * (y as usize * self.width + x as usize);
        for (k, c) in [colour.0, colour.1, colour.2].into_iter().enumerate() {
            let old = self.data[i + k] as f64;
            self.data[i + k] = (old + (c as f64 - old) * a).round() as u8;
        }
    }

    pub fn fill_rect(&mut self, x: f64, y: f64, w: f64, h: f64, colour: Rgb) {
        let (x0, y0) = (x.floor() as i64, y.floor() as i64);
        let (x1, y1) = ((x + w).ceil() as i64, (y + h).ceil() as i64);
        for py in y0..y1 {
            for px in x0..x1 {
                // Coverage of the pixel square by the rectangle.
                let cx = ((px + 1) as f64).min(x + w) - (px as f64).max(x);
                let cy = ((py + 1) as f64).min(y + h) - (py as f64).max(y);
                self.blend(px, py, colour, cx.max(0.0) * cy.max(0.0));
            }
        }
    }

    /// An antialiased line segment of the given width, with round caps.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, colour: Rgb) {
        let r = width / 2.0;
        let (x0, x1) = ((a.0.min(b.0) - r - 1.0).floor() as i64, (a.0.max(b.0) + r + 1.0).ceil() as i64);
        let (y0, y1) = ((a.1.min(b.1) - r - 1.0).floor() as i64, (a.1.max(b.1) + r + 1.0).ceil() as i64);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        for py in y0..=y1 {
            for px in x0..=x1 {
                let (qx, qy) = (px as f64 + 0.5, py as f64 + 0.5);
                let t = if len2 > 0.0 { (((qx - a.0) * dx + (qy - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let (ex, ey) = (qx - (a.0 + t * dx), qy - (a.1 + t * dy));
                let distance = (ex * ex + ey * ey).sqrt();
                self.blend(px, py, colour, (r + 0.5 - distance).clamp(0.0, 1.0));
            }
        }
    }

    /// A dashed line.
    pub fn dashed_line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, dash: f64, colour: Rgb) {
        let length = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let steps = (length / dash).ceil().max(1.0) as usize;
        for k in (0..steps).step_by(2) {
            let t0 = k as f64 / steps as f64;
            let t1 = ((k + 1) as f64 / steps as f64).min(1.0);
            let p = |t: f64| (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
            self.line(p(t0), p(t1), width, colour);
        }
    }

    /// An antialiased filled disc.
    pub fn disc(&mut self, c: (f64, f64), r: f64, colour: Rgb) {
        for py in (c.1 - r - 1.0).floor() as i64..=(c.1 + r + 1.0).ceil() as i64 {
            for px in (c.0 - r - 1.0).floor() as i64..=(c.0 + r + 1.0).ceil() as i64 {
                let d = ((px as f64 + 0.5 - c.0).powi(2) + (py as f64 + 0.5 - c.1).powi(2)).sqrt();
                self.blend(px, py, colour, (r + 0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    /// A filled convex or simple polygon (even-odd), 4 × 4 supersampled for its edges.
    pub fn polygon(&mut self, points: &[(f64, f64)], colour: Rgb, opacity: f64) {
        if points.len() < 3 {
            return;
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        let inside = |x: f64, y: f64| {
            let mut odd = false;
            for i in 0..points.len() {
                let (a, b) = (points[i], points[(i + 1) % points.len()]);
                if (a.1 > y) != (b.1 > y) && x < a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1) {
                    odd = !odd;
                }
            }
            odd
        };
        for py in y0.floor() as i64..=y1.ceil() as i64 {
            for px in x0.floor() as i64..=x1.ceil() as i64 {
                let mut hits = 0;
                for sy in 0..4 {
                    for sx in 0..4 {
                        if inside(px as f64 + (sx as f64 + 0.5) / 4.0, py as f64 + (sy as f64 + 0.5) / 4.0) {
                            hits += 1;
                        }
                    }
                }
                self.blend(px, py, colour, opacity * hits as f64 / 16.0);
            }
        }
    }

    /// The width in pixels of `text` at `scale` (8 × `scale` pixels per character).
    pub fn text_width(text: &str, scale: usize) -> usize {
        text.chars().count() * 8 * scale
    }

    /// Draws `text` with its top-left corner at `(x, y)`, each font pixel `scale × scale`. Characters
    /// outside ASCII are drawn as `?`.
    pub fn text(&mut self, x: i64, y: i64, scale: usize, colour: Rgb, text: &str) {
        for (k, ch) in text.chars().enumerate() {
            let code = if ch.is_ascii() { ch as usize } else { b'?' as usize };
            let glyph = BASIC_LEGACY[code];
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 1 {
                        for sy in 0..scale {
                            for sx in 0..scale {
                                let px = x + ((k * 8 + col) * scale + sx) as i64;
                                let py = y + (row * scale + sy) as i64;
                                self.blend(px, py, colour, 1.0);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Copies `other` onto this canvas with its top-left corner at `(x, y)`.
    pub fn blit(&mut self, other: &Canvas, x: usize, y: usize) {
        for row in 0..other.height {
            if y + row >= self.height {
                break;
            }
            for col in 0..other.width {
                if x + col >= self.width {
                    break;
                }
                let (src, dst) = (3 * (row * other.width + col), 3 * ((y + row) * self.width + x + col));
                self.data[dst..dst + 3].copy_from_slice(&other.data[src..src + 3]);
            }
        }
    }

    /// The image as PNG bytes (8-bit sRGB).
    pub fn to_png(&self) -> Vec<u8> {
        encode_png(self.width, self.height, &self.data)
    }
}

/// PNG bytes of an 8-bit RGB image.
pub fn encode_png(width: usize, height: usize, rgb: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width as u32, height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().expect("writing to memory");
        writer.write_image_data(rgb).expect("writing to memory");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_cover_what_they_should() {
        let mut c = Canvas::new(40, 20, Rgb::WHITE);
        c.fill_rect(10.0, 5.0, 4.0, 4.0, Rgb::BLACK);
        assert_eq!(c.get(11, 6), Rgb::BLACK);
        assert_eq!(c.get(20, 6), Rgb::WHITE);
        c.disc((30.0, 10.0), 3.0, Rgb(255, 0, 0));
        assert_eq!(c.get(30, 10), Rgb(255, 0, 0));
        assert_eq!(c.get(36, 10), Rgb::WHITE);
        c.polygon(&[(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)], Rgb(0, 0, 255), 1.0);
        assert_eq!(c.get(1, 1), Rgb(0, 0, 255));
        assert_eq!(c.get(7, 7), Rgb::WHITE);
        c.text(0, 12, 1, Rgb::BLACK, "I");
        assert!((12..20).any(|y| (0..8).any(|x| c.get(x, y) == Rgb::BLACK)));
    }

    #[test]
    fn png_round_trips_through_a_decoder() {
        let mut c = Canvas::new(5, 3, Rgb(1, 2, 3));
        c.blend(4, 2, Rgb(200, 100, 50), 1.0);
        let bytes = c.to_png();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buffer).unwrap();
        assert_eq!((info.width, info.height), (5, 3));
        assert_eq!(&buffer[..3], &[1, 2, 3]);
        assert_eq!(&buffer[3 * 14..3 * 15], &[200, 100, 50]);
    }
}
