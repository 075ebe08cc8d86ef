//! A log-log plot of discrepancy against n, per pattern, with reference slopes.

use super::canvas::Rgb;
use super::painter::{Anchor, Painter};

/// The plot's width without the legend.
pub const WIDTH: f64 = 900.0;
/// The plot's height.
pub const HEIGHT: f64 = 640.0;

/// One line of the plot.
pub struct Series {
    /// Its legend.
    pub name: String,
    /// `(n, value)` points.
    pub points: Vec<(f64, f64)>,
    /// Its colour.
    pub colour: Rgb,
    /// Dashed (the searched rows) or solid.
    pub dashed: bool,
}

/// A qualitative palette with enough distinct colours for every pattern.
pub const PALETTE: [&str; 17] = [
    "#000000", "#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#46f0f0", "#f032e6", "#9a6324", "#008080",
    "#800000", "#808000", "#000075", "#a9a9a9", "#bcbd22", "#17becf", "#ff7f0e",
];

/// Draws the series (`axis` names their values) and the `n^(-1/2)` and `n^(-3/4)` reference slopes (both through the first
/// series' first point: for the grid, `n^(-1/2)` is its own law `1/(2√n)`), with a legend.
pub fn draw(p: &mut dyn Painter, title: &str, axis: &str, series: &[Series]) {
    draw_scaled(p, title, axis, series, 0.0);
}

/// As [`draw`], for values multiplied by `n^scaled` (0.75 for `c = D·n^(3/4)`): the reference
/// slopes are the same two laws of `D`, so their lines rise by `scaled` (`D ~ n^(-3/4)` is flat).
pub fn draw_scaled(p: &mut dyn Painter, title: &str, axis: &str, series: &[Series], scaled: f64) {
    let (left, top, plot_w, plot_h) = (80.0, 50.0, 560.0, 520.0);
    p.rect(0.0, 0.0, WIDTH, HEIGHT, Rgb::WHITE);
    p.text((left + plot_w / 2.0, 25.0), 16.0, Anchor::Middle, Rgb::BLACK, title);
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.iter().copied()).filter(|&(_, v)| v > 0.0).collect();
    let (mut n0, mut n1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(n, v) in &all {
        n0 = n0.min(n);
        n1 = n1.max(n);
        v0 = v0.min(v);
        v1 = v1.max(v);
    }
    let anchor = series.first().and_then(|s| s.points.first().copied()).unwrap_or((n0, v1));
    let reference = |exponent: f64, n: f64| anchor.1 * (n / anchor.0).powf(exponent + scaled);
    v0 = v0.min(reference(-0.75, n1));
    let (ln0, ln1) = ((n0 / 1.25).log10(), (n1 * 1.25).log10());
    let (lv0, lv1) = ((v0 / 1.4).log10(), (v1 * 1.4).log10());
    let to = |n: f64, v: f64| {
        (left + (n.log10() - ln0) / (ln1 - ln0) * plot_w, top + (lv1 - v.log10()) / (lv1 - lv0) * plot_h)
    };
    // Grid and ticks at 1, 2, 5 × powers of ten.
    for e in (ln0.floor() as i32)..=(ln1.ceil() as i32) {
        for m in [1.0, 2.0, 5.0] {
            let n = m * 10f64.powi(e);
            if n.log10() < ln0 || n.log10() > ln1 {
                continue;
            }
            let (x, _) = to(n, 1.0);
            p.line((x, top), (x, top + plot_h), Rgb(235, 235, 235), 1.0, false);
            p.text((x, top + plot_h + 16.0), 12.0, Anchor::Middle, Rgb::BLACK, &format!("{n}"));
        }
    }
    for e in (lv0.floor() as i32)..=(lv1.ceil() as i32) {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(e);
            if v.log10() < lv0 || v.log10() > lv1 {
                continue;
            }
            let (_, y) = to(1.0, v);
            p.line((left, y), (left + plot_w, y), Rgb(235, 235, 235), 1.0, false);
            p.text((left - 8.0, y), 12.0, Anchor::End, Rgb::BLACK, &format!("{v}"));
        }
    }
    p.frame(left, top, plot_w, plot_h, Rgb(60, 60, 60), 1.0);
    p.text((left + plot_w / 2.0, top + plot_h + 40.0), 14.0, Anchor::Middle, Rgb::BLACK, "n (points per pixel)");
    p.text((left, top - 12.0), 13.0, Anchor::Start, Rgb::BLACK, axis);
    let labels = if scaled == 0.0 { ["n^(-1/2)", "n^(-3/4)"] } else { ["D ~ n^(-1/2)", "D ~ n^(-3/4)"] };
    let references = [(-0.5, labels[0]), (-0.75, labels[1])]
        .map(|(exponent, label)| (to(anchor.0, reference(exponent, anchor.0)), to(n1, reference(exponent, n1)), label));
    for (a, b, _) in references {
        p.line(a, b, Rgb::GREY, 1.5, true);
    }
    for s in series {
        let pts: Vec<(f64, f64)> = s.points.iter().filter(|&&(_, v)| v > 0.0).map(|&(n, v)| to(n, v)).collect();
        for w in pts.windows(2) {
            p.line(w[0], w[1], s.colour, 2.0, s.dashed);
        }
        for &q in &pts {
            p.disc(q, 3.5, s.colour);
        }
    }
    // The reference lines' labels, last: inside the frame just above each line's right end (beside
    // it, the label crossed the frame), on white so that no data line runs through it.
    for (_, b, label) in references {
        let width = super::painter::text_width(label, 12.0);
        p.rect(b.0 - 8.0 - width, b.1 - 18.0, width + 4.0, 16.0, Rgb::WHITE);
        p.text((b.0 - 6.0, b.1 - 10.0), 12.0, Anchor::End, Rgb::GREY, label);
    }
    // Legend.
    let (lx, mut ly) = (left + plot_w + 70.0, top + 10.0);
    for s in series {
        p.line((lx, ly), (lx + 24.0, ly), s.colour, 2.0, s.dashed);
        p.disc((lx + 12.0, ly), 3.5, s.colour);
        p.text((lx + 32.0, ly), 13.0, Anchor::Start, Rgb::BLACK, &s.name);
        ly += 24.0;
    }
}
