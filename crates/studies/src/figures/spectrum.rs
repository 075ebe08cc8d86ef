//! The power spectrum figure, the way UTK and PSA draw it: the periodogram as an image (white
//! noise is mid grey), beside its radial average and its anisotropy in decibels.

use super::canvas::Rgb;
use super::painter::{Anchor, Painter};
use jaggies::measures::spectrum::Spectrum;
use jaggies::text::format_significant;

/// The figure's size.
pub const WIDTH: f64 = 1320.0;
/// The figure's height.
pub const HEIGHT: f64 = 510.0;

/// Draws `s` with a title.
pub fn draw(p: &mut dyn Painter, s: &Spectrum, title: &str) {
    p.rect(0.0, 0.0, WIDTH, HEIGHT, Rgb::WHITE);
    p.text((WIDTH / 2.0, 26.0), 17.0, Anchor::Middle, Rgb::BLACK, title);
    let (top, size) = (60.0, 360.0);
    // The periodogram: P/2 as grey (P = 1, white noise, is mid grey; P ≥ 2 white), k = 0 black.
    let side = 2 * s.radius + 1;
    let cell = size / side as f64;
    let left = 40.0;
    for row in 0..side {
        for col in 0..side {
            let p_value = s.power[row * side + col];
            let centre = row == s.radius && col == s.radius;
            let grey = if centre { 0 } else { ((p_value / 2.0).clamp(0.0, 1.0) * 255.0).round() as u8 };
            // Rows run from k_y = −R (bottom) to R (top).
            let y = top + (side - 1 - row) as f64 * cell;
            p.rect(left + col as f64 * cell, y, cell + 0.01, cell + 0.01, Rgb(grey, grey, grey));
        }
    }
    p.frame(left, top, size, size, Rgb(60, 60, 60), 1.0);
    p.text(
        (left + size / 2.0, top + size + 22.0),
        13.0,
        Anchor::Middle,
        Rgb::BLACK,
        &format!("periodogram, |kx|, |ky| <= {}", s.radius),
    );
    let rings: Vec<(f64, f64)> = s.radial.iter().enumerate().skip(1).map(|(r, &v)| (r as f64 + 0.5, v)).collect();
    let radial_max = rings.iter().map(|r| r.1).fold(2.0, f64::max) * 1.05;
    plot(p, (460.0, top, 380.0, size), &rings, (0.0, radial_max), Some(1.0), "radial average P");
    let anisotropy: Vec<(f64, f64)> = s
        .anisotropy
        .iter()
        .enumerate()
        .skip(1)
        .filter(|&(_, &a)| a > 0.0)
        .map(|(r, &a)| (r as f64 + 0.5, 10.0 * a.log10()))
        .collect();
    let (lo, hi) = anisotropy.iter().fold((-20.0f64, 10.0f64), |(l, h), &(_, v)| (l.min(v - 1.0), h.max(v + 1.0)));
    // A single white-noise realisation has anisotropy 1 (0 dB); averaging R realisations lowers
    // that to 1/R.
    let white = 10.0 * (1.0 / s.realisations as f64).log10();
    plot(p, (900.0, top, 380.0, size), &anisotropy, (lo, hi), Some(white), "anisotropy (dB)");
    p.text(
        (WIDTH / 2.0, HEIGHT - 14.0),
        13.0,
        Anchor::Middle,
        Rgb::GREY,
        &format!(
            "{} points, {} realisation{}; grey level P/2 (white noise: mid grey); dashed: white noise",
            s.n,
            s.realisations,
            if s.realisations == 1 { "" } else { "s" }
        ),
    );
}

/// A line plot of `(ρ, value)` in a box, with a dashed reference level.
fn plot(
    p: &mut dyn Painter,
    (left, top, w, h): (f64, f64, f64, f64),
    points: &[(f64, f64)],
    (lo, hi): (f64, f64),
    reference: Option<f64>,
    label: &str,
) {
    let rho_max = points.last().map_or(1.0, |q| q.0 + 0.5);
    let to = |x: f64, y: f64| (left + x / rho_max * w, top + (hi - y) / (hi - lo) * h);
    for i in 0..=4 {
        let v = lo + (hi - lo) * i as f64 / 4.0;
        let (_, y) = to(0.0, v);
        p.line((left, y), (left + w, y), Rgb(235, 235, 235), 1.0, false);
        p.text((left - 6.0, y), 11.0, Anchor::End, Rgb::BLACK, &format_significant(v, 3));
    }
    for i in 0..=4 {
        let x = rho_max * i as f64 / 4.0;
        let (px, _) = to(x, lo);
        p.text((px, top + h + 16.0), 11.0, Anchor::Middle, Rgb::BLACK, &format!("{:.0}", x));
    }
    if let Some(r) = reference {
        if r > lo && r < hi {
            p.line(to(0.0, r), to(rho_max, r), Rgb::GREY, 1.0, true);
        }
    }
    for pair in points.windows(2) {
        p.line(to(pair[0].0, pair[0].1), to(pair[1].0, pair[1].1), Rgb::hex("#4363d8"), 1.8, false);
    }
    p.frame(left, top, w, h, Rgb(60, 60, 60), 1.0);
    p.text(
        (left + w / 2.0, top + h + 34.0),
        13.0,
        Anchor::Middle,
        Rgb::BLACK,
        &format!("{label} against frequency |k|"),
    );
}
