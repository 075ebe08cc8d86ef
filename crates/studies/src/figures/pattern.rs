//! A pattern in the pixel with its worst half-plane shaded.

use super::canvas::Rgb;
use super::painter::{fitted, Anchor, Painter};
use jaggies::construct::{clip_pixel_left_of, line_in_pixel};
use jaggies::discrepancy::Discrepancy;
use jaggies::sampling::layout;
use jaggies::text::format_significant;
use jaggies::Point;

/// The figure's width.
pub const WIDTH: f64 = 640.0;
/// The figure's height.
pub const HEIGHT: f64 = 720.0;

/// Draws the pixel, the samples (those in the witness half-plane darker), the witness half-plane
/// shaded with its boundary line, the stratum grid if asked, and the value.
pub fn draw(p: &mut dyn Painter, points: &[Point], d: &Discrepancy, strata: bool, title: &str) {
    let (x0, y0, size) = (60.0, 90.0, 520.0);
    let to = |q: Point| (x0 + q.x * size, y0 + (1.0 - q.y) * size);
    p.rect(0.0, 0.0, WIDTH, HEIGHT, Rgb::WHITE);
    // Long titles are cut to the figure's width, and the font steps down first.
    let title_size = if super::painter::text_width(title, 20.0) > WIDTH - 20.0 { 14.0 } else { 20.0 };
    p.text((WIDTH / 2.0, 28.0), title_size, Anchor::Middle, Rgb::BLACK, &fitted(title, title_size, WIDTH - 20.0));
    p.text(
        (WIDTH / 2.0, 58.0),
        16.0,
        Anchor::Middle,
        Rgb::BLACK,
        &format!("half-plane discrepancy {}", format_significant(d.value, 6)),
    );
    p.rect(x0, y0, size, size, Rgb(250, 250, 250));
    if strata {
        let (rows, columns) = layout(points.len());
        for i in 1..columns {
            let x = x0 + size * i as f64 / columns as f64;
            p.line((x, y0), (x, y0 + size), Rgb::LIGHT_GREY, 1.0, false);
        }
        for j in 1..rows {
            let y = y0 + size * j as f64 / rows as f64;
            p.line((x0, y), (x0 + size, y), Rgb::LIGHT_GREY, 1.0, false);
        }
    }
    let w = &d.witness;
    // The witness is the half-plane left of its directed line.
    let (a, b) = (w.through[0], w.through[1]);
    let (len, polygon) = clip_pixel_left_of(a, b);
    let shade: Vec<(f64, f64)> = polygon[..len].iter().map(|&q| to(q)).collect();
    let excess = w.count as f64 / d.n as f64 > w.area;
    let colour = if excess { Rgb::hex("#d95f02") } else { Rgb::hex("#1b9e77") };
    p.polygon(&shade, colour, 0.28);
    // The boundary line across the pixel.
    if let Some((u, v)) = line_in_pixel(a, b) {
        p.line(to(u), to(v), colour, 2.0, true);
    }
    p.frame(x0, y0, size, size, Rgb(60, 60, 60), 1.5);
    // Dots shrink as points multiply, gently (area ∝ 1/√n): 4.5 pixels for 16 points, 2.25 for
    // 256, at least 1.
    let radius = (4.5 * (16.0 / points.len() as f64).powf(0.25)).clamp(1.0, 4.5);
    for &q in points {
        let inside = w.contains(q);
        p.disc(to(q), radius, if inside { Rgb::hex("#2b2b2b") } else { Rgb::hex("#3a6fb0") });
    }
    let kind = if w.closed { "closed" } else { "open" };
    let first = format!(
        "worst {} half-plane (shaded): {} of {} points, area {}",
        kind,
        w.count,
        d.n,
        format_significant(w.area, 5)
    );
    let second = format!(
        "{}{}",
        if excess { "too many points for its area" } else { "too few points for its area" },
        if strata {
            let (rows, columns) = layout(points.len());
            format!("; strata {rows} x {columns}")
        } else {
            String::new()
        }
    );
    p.text((WIDTH / 2.0, y0 + size + 28.0), 15.0, Anchor::Middle, Rgb::BLACK, &first);
    p.text((WIDTH / 2.0, y0 + size + 50.0), 15.0, Anchor::Middle, Rgb::GREY, &second);
}
