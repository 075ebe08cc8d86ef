//! One drawing interface for both outputs: each figure is written once, against [`Painter`], and
//! rendered as SVG ([`super::svg::Svg`]) or PNG ([`super::canvas::Canvas`]).

use super::canvas::{Canvas, Rgb};
use super::svg::Svg;

/// Text anchoring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// What a figure draws with.
pub trait Painter {
    /// A filled rectangle.
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: Rgb);
    /// A rectangle's outline.
    fn frame(&mut self, x: f64, y: f64, w: f64, h: f64, stroke: Rgb, width: f64);
    /// A filled polygon with the given opacity.
    fn polygon(&mut self, points: &[(f64, f64)], fill: Rgb, opacity: f64);
    /// A line, solid or dashed.
    fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: Rgb, width: f64, dashed: bool);
    /// A filled disc.
    fn disc(&mut self, c: (f64, f64), r: f64, fill: Rgb);
    /// Text whose baseline-ish middle is at `at.1`; `size` is the height in pixels.
    fn text(&mut self, at: (f64, f64), size: f64, anchor: Anchor, colour: Rgb, text: &str);
}

/// The width of `text` at `size`, as the drawings estimate it (the bitmap font's `8 × scale` per
/// character, about `0.6 × size` in SVG sans-serif).
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * (size / 9.0).floor().max(1.0) * 8.0
}

/// `text` cut to fit `width` at `size`, with `...` when cut (the bitmap font has no ellipsis).
pub fn fitted(text: &str, size: f64, width: f64) -> String {
    if text_width(text, size) <= width {
        return text.to_string();
    }
    let per_char = (size / 9.0).floor().max(1.0) * 8.0;
    let keep = ((width / per_char) as usize).saturating_sub(3);
    format!("{}...", text.chars().take(keep).collect::<String>())
}

/// A colour as CSS: `#rrggbb`.
pub fn css(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

impl Painter for Svg {
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: Rgb) {
        Svg::rect(self, x, y, w, h, &css(fill), "none", 0.0);
    }
    fn frame(&mut self, x: f64, y: f64, w: f64, h: f64, stroke: Rgb, width: f64) {
        Svg::rect(self, x, y, w, h, "none", &css(stroke), width);
    }
    fn polygon(&mut self, points: &[(f64, f64)], fill: Rgb, opacity: f64) {
        let list: Vec<String> = points.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
        self.raw(&format!(
            r#"<polygon points="{}" fill="{}" fill-opacity="{opacity}" stroke="none"/>"#,
            list.join(" "),
            css(fill)
        ));
    }
    fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: Rgb, width: f64, dashed: bool) {
        let extra = if dashed { r#"stroke-dasharray="6,4""# } else { "" };
        Svg::line(self, a, b, &css(stroke), width, extra);
    }
    fn disc(&mut self, c: (f64, f64), r: f64, fill: Rgb) {
        Svg::circle(self, c, r, &css(fill), "none");
    }
    fn text(&mut self, at: (f64, f64), size: f64, anchor: Anchor, colour: Rgb, text: &str) {
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        self.raw(&format!(
            r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}" fill="{}" dominant-baseline="middle">{}</text>"#,
            at.0,
            at.1,
            css(colour),
            text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
        ));
    }
}

impl Painter for Canvas {
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: Rgb) {
        self.fill_rect(x, y, w, h, fill);
    }
    fn frame(&mut self, x: f64, y: f64, w: f64, h: f64, stroke: Rgb, width: f64) {
        for (a, b) in
            [((x, y), (x + w, y)), ((x + w, y), (x + w, y + h)), ((x + w, y + h), (x, y + h)), ((x, y + h), (x, y))]
        {
            Canvas::line(self, a, b, width, stroke);
        }
    }
    fn polygon(&mut self, points: &[(f64, f64)], fill: Rgb, opacity: f64) {
        Canvas::polygon(self, points, fill, opacity);
    }
    fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: Rgb, width: f64, dashed: bool) {
        if dashed {
            self.dashed_line(a, b, width, 6.0, stroke);
        } else {
            Canvas::line(self, a, b, width, stroke);
        }
    }
    fn disc(&mut self, c: (f64, f64), r: f64, fill: Rgb) {
        Canvas::disc(self, c, r, fill);
    }
    fn text(&mut self, at: (f64, f64), size: f64, anchor: Anchor, colour: Rgb, text: &str) {
        // The bitmap font is 8 × 8: whole multiples only, doubled from 18 pixels up.
        let scale = ((size / 9.0).floor() as usize).max(1);
        let width = Canvas::text_width(text, scale) as f64;
        let x = match anchor {
            Anchor::Start => at.0,
            Anchor::Middle => at.0 - width / 2.0,
            Anchor::End => at.0 - width,
        };
        Canvas::text(self, x.round() as i64, (at.1 - 4.0 * scale as f64).round() as i64, scale, colour, text);
    }
}

/// The two outputs of a figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A raster image.
    Png,
    /// A vector drawing.
    Svg,
}

impl Format {
    /// The format a file name's extension names (`.png`, `.svg`, any case), if any.
    pub fn of_path(path: &std::path::Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            _ => None,
        }
    }
}

/// Draws a `width × height` figure with `draw` and returns its bytes in `format`.
pub fn draw_figure(format: Format, width: f64, height: f64, draw: impl Fn(&mut dyn Painter)) -> Vec<u8> {
    match format {
        Format::Svg => {
            let mut svg = Svg::new(width, height);
            draw(&mut svg);
            svg.finish().into_bytes()
        }
        Format::Png => {
            let mut canvas = Canvas::new(width as usize, height as usize, Rgb::WHITE);
            draw(&mut canvas);
            canvas.to_png()
        }
    }
}
