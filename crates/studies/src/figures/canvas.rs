//! A raster canvas for figures: antialiased shapes by `tiny-skia`, text in an 8 × 8 bitmap font
//! (`font8x8`, scaled by whole multiples, so it stays crisp without a font file), PNG encoding.
//! Colours are 8-bit sRGB and blend in sRGB space, which is what figure viewers expect (rendered
//! images, which must average linear radiance, are converted to sRGB before they get here).
//!
//! This replaces a hand-written canvas (`crates/raster`: scanline polygons, Wu lines, discs by
//! coverage) with `tiny-skia`, which does antialiased paths, strokes and dashes well.

use font8x8::legacy::BASIC_LEGACY;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, PixmapPaint, Rect, Stroke, StrokeDash, Transform};

/// An 8-bit sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// White.
    pub const WHITE: Rgb = Rgb(255, 255, 255);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey, for secondary text.
    pub const GREY: Rgb = Rgb(128, 128, 128);
    /// Light grey, for grid lines.
    pub const LIGHT_GREY: Rgb = Rgb(220, 220, 220);

    /// From `#rrggbb` (black if it is not one).
    pub fn hex(s: &str) -> Rgb {
        let v = u32::from_str_radix(s.trim_start_matches('#'), 16).unwrap_or(0);
        Rgb((v >> 16) as u8, (v >> 8) as u8, v as u8)
    }

    fn paint(self, opacity: f64) -> Paint<'static> {
        let mut paint = Paint::default();
        paint.set_color(Color::from_rgba8(self.0, self.1, self.2, (opacity.clamp(0.0, 1.0) * 255.0).round() as u8));
        paint.anti_alias = true;
        paint
    }
}

/// An RGB figure under construction.
pub struct Canvas {
    pixmap: Pixmap,
}

impl Canvas {
    /// A canvas of `width × height` pixels filled with `background` (at least 1 × 1).
    pub fn new(width: usize, height: usize, background: Rgb) -> Canvas {
        let mut pixmap = Pixmap::new(width.max(1) as u32, height.max(1) as u32).expect("a canvas of positive size");
        pixmap.fill(Color::from_rgba8(background.0, background.1, background.2, 255));
        Canvas { pixmap }
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.pixmap.width() as usize
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.pixmap.height() as usize
    }

    /// The colour at `(x, y)`.
    pub fn get(&self, x: usize, y: usize) -> Rgb {
        let p = self.pixmap.pixel(x as u32, y as u32).expect("a pixel of the canvas").demultiply();
        Rgb(p.red(), p.green(), p.blue())
    }

    /// A filled rectangle.
    pub fn fill_rect(&mut self, x: f64, y: f64, w: f64, h: f64, colour: Rgb) {
        if let Some(rect) = Rect::from_xywh(x as f32, y as f32, w as f32, h as f32) {
            self.pixmap.fill_rect(rect, &colour.paint(1.0), Transform::identity(), None);
        }
    }

    fn stroke(&mut self, a: (f64, f64), b: (f64, f64), width: f64, colour: Rgb, dash: Option<f64>) {
        let mut path = PathBuilder::new();
        path.move_to(a.0 as f32, a.1 as f32);
        path.line_to(b.0 as f32, b.1 as f32);
        let Some(path) = path.finish() else { return };
        let mut stroke = Stroke { width: width as f32, ..Stroke::default() };
        stroke.dash = dash.and_then(|d| StrokeDash::new(vec![d as f32, d as f32 * 2.0 / 3.0], 0.0));
        self.pixmap.stroke_path(&path, &colour.paint(1.0), &stroke, Transform::identity(), None);
    }

    /// An antialiased line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, colour: Rgb) {
        self.stroke(a, b, width, colour, None);
    }

    /// A dashed line with dashes of length `dash`.
    pub fn dashed_line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, dash: f64, colour: Rgb) {
        self.stroke(a, b, width, colour, Some(dash));
    }

    /// A filled disc.
    pub fn disc(&mut self, c: (f64, f64), r: f64, colour: Rgb) {
        if let Some(path) = PathBuilder::from_circle(c.0 as f32, c.1 as f32, r as f32) {
            self.pixmap.fill_path(&path, &colour.paint(1.0), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// A filled polygon with the given opacity.
    pub fn polygon(&mut self, points: &[(f64, f64)], colour: Rgb, opacity: f64) {
        let mut path = PathBuilder::new();
        for (k, &(x, y)) in points.iter().enumerate() {
            if k == 0 {
                path.move_to(x as f32, y as f32);
            } else {
                path.line_to(x as f32, y as f32);
            }
        }
        path.close();
        if let Some(path) = path.finish() {
            self.pixmap.fill_path(&path, &colour.paint(opacity), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// The width in pixels of `text` at `scale` (8 × scale per character).
    pub fn text_width(text: &str, scale: usize) -> usize {
        text.chars().count() * 8 * scale
    }

    /// `text` with its top-left corner at `(x, y)`, each font pixel `scale × scale`; characters
    /// outside the font's basic Latin range are drawn as `?`.
    pub fn text(&mut self, x: i64, y: i64, scale: usize, colour: Rgb, text: &str) {
        let paint = colour.paint(1.0);
        let s = scale as f32;
        for (k, c) in text.chars().enumerate() {
            let glyph = BASIC_LEGACY.get(c as usize).copied().unwrap_or(BASIC_LEGACY['?' as usize]);
            let left = x as f32 + (k * 8 * scale) as f32;
            for (row, bits) in glyph.iter().enumerate() {
                for column in 0..8 {
                    if bits >> column & 1 == 1 {
                        let rect = Rect::from_xywh(left + column as f32 * s, y as f32 + row as f32 * s, s, s);
                        if let Some(rect) = rect {
                            self.pixmap.fill_rect(rect, &paint, Transform::identity(), None);
                        }
                    }
                }
            }
        }
    }

    /// Copies `image` (8-bit sRGB bytes, `width × height × 3`, rows from the top) with its top-left
    /// corner at `(x, y)`.
    pub fn blit_rgb(&mut self, width: usize, height: usize, rgb: &[u8], x: usize, y: usize) {
        assert_eq!(rgb.len(), width * height * 3, "RGB bytes of the wrong size");
        let mut rgba = Vec::with_capacity(width * height * 4);
        for p in rgb.chunks_exact(3) {
            rgba.extend([p[0], p[1], p[2], 255]);
        }
        let size = tiny_skia::IntSize::from_wh(width as u32, height as u32).expect("a positive size");
        let source = Pixmap::from_vec(rgba, size).expect("RGBA bytes of the right size");
        self.pixmap.draw_pixmap(
            x as i32,
            y as i32,
            source.as_ref(),
            &PixmapPaint::default(),
            Transform::identity(),
            None,
        );
    }

    /// The figure as PNG bytes.
    pub fn to_png(&self) -> Vec<u8> {
        self.pixmap.encode_png().expect("encoding a PNG in memory")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_cover_what_they_should() {
        let mut c = Canvas::new(40, 30, Rgb::WHITE);
        c.fill_rect(2.0, 2.0, 6.0, 6.0, Rgb::BLACK);
        assert_eq!(c.get(4, 4), Rgb::BLACK);
        assert_eq!(c.get(20, 20), Rgb::WHITE);
        c.disc((20.0, 15.0), 5.0, Rgb(200, 0, 0));
        assert_eq!(c.get(20, 15), Rgb(200, 0, 0));
        assert_eq!(c.get(20, 25), Rgb::WHITE);
        c.polygon(&[(30.0, 2.0), (38.0, 2.0), (38.0, 10.0)], Rgb(0, 0, 200), 1.0);
        assert_eq!(c.get(36, 4), Rgb(0, 0, 200));
        assert_eq!(c.get(31, 9), Rgb::WHITE, "below the diagonal is outside the triangle");
        c.text(2, 20, 1, Rgb::BLACK, "I");
        assert!((20..28).any(|y| (2..10).any(|x| c.get(x, y) == Rgb::BLACK)), "the glyph is drawn");
        c.blit_rgb(2, 1, &[0, 255, 0, 0, 0, 255], 0, 29);
        assert_eq!((c.get(0, 29), c.get(1, 29)), (Rgb(0, 255, 0), Rgb(0, 0, 255)));
    }

    #[test]
    fn png_bytes_are_a_png_of_the_size() {
        let png = Canvas::new(17, 5, Rgb::WHITE).to_png();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 17);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 5);
    }
}
