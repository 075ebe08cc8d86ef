//! The dual arrangement, its vertices coloured by level, beside the primal points.

use super::svg::{viridis, Svg};
use jaggies::arrangement::{levels::Levels, Arrangement, VertexKind};
use jaggies::dual::{crossing, dual_line};
use jaggies::Point;

/// The figure as SVG text. The left panel shows the dual lines `p*: y = px·x − py` in a window
/// holding the crossings (all of them, or the middle 90% when a few lie far away, with a note;
/// axes scaled independently);
/// each crossing is a dot coloured by its level (the number of points strictly below the primal
/// line through it). The right panel shows the sample points in the pixel.
pub fn arrangement_svg(arrangement: &Arrangement, levels: &Levels, points: &[Point]) -> String {
    let (panel, margin, top) = (520.0, 50.0, 60.0);
    let mut svg = Svg::new(2.0 * panel + 3.0 * margin + 70.0, panel + top + margin + 10.0);
    let lines = arrangement.lines();
    let crossings: Vec<(Point, u32)> = arrangement
        .crossings()
        .filter_map(|v| match arrangement.vertex_kind(v) {
            VertexKind::Crossing(a, b) => Some((crossing(lines[a as usize], lines[b as usize]), levels.level(v))),
            _ => None,
        })
        .collect();
    let (max_level, _) = levels.statistics(arrangement);

    // The window: every crossing if they are spread evenly, else the middle 90% of them (nearly
    // parallel dual lines meet very far away, and one such crossing would squeeze all the others
    // into a dot), padded; without crossings (parallel lines), x in [-1, 1].
    let window = |mut values: Vec<f64>| -> (f64, f64) {
        values.sort_by(f64::total_cmp);
        let (lo, hi) = (values[0], values[values.len() - 1]);
        let (q_lo, q_hi) = (values[values.len() / 20], values[values.len() - 1 - values.len() / 20]);
        if hi - lo <= 3.0 * (q_hi - q_lo) {
            (lo, hi)
        } else {
            (q_lo, q_hi)
        }
    };
    let (x0, x1, mut y0, mut y1);
    if crossings.is_empty() {
        (x0, x1) = (-1.0, 1.0);
        (y0, y1) = (f64::MAX, f64::MIN);
    } else {
        (x0, x1) = window(crossings.iter().map(|(c, _)| c.x).collect());
        let ys: Vec<f64> = crossings.iter().filter(|(c, _)| c.x >= x0 && c.x <= x1).map(|(c, _)| c.y).collect();
        (y0, y1) = window(ys);
    }
    if crossings.len() <= 1 {
        for &p in lines {
            for x in [x0, x1] {
                y0 = y0.min(dual_line(p).at(x));
                y1 = y1.max(dual_line(p).at(x));
            }
        }
    }
    let outside = crossings.iter().filter(|(c, _)| c.x < x0 || c.x > x1 || c.y < y0 || c.y > y1).count();
    let pad = |lo: f64, hi: f64| {
        let span = if hi > lo { hi - lo } else { 1.0 };
        (lo - 0.06 * span, hi + 0.06 * span)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let (left, right_panel) = (margin, 2.0 * margin + panel + 70.0);
    let to_dual = |p: Point| (left + (p.x - x0) / (x1 - x0) * panel, top + (y1 - p.y) / (y1 - y0) * panel);

    svg.text(
        (left + panel / 2.0, 28.0),
        16.0,
        "middle",
        &format!("dual arrangement: {} lines, {} crossings, levels 0..{}", lines.len(), crossings.len(), max_level),
    );
    svg.raw(&format!(
        r#"<clipPath id="window"><rect x="{left}" y="{top}" width="{panel}" height="{panel}"/></clipPath>"#
    ));
    svg.rect(left, top, panel, panel, "none", "#444", 1.0);
    let stroke = if lines.len() > 60 { 0.3 } else { 0.8 };
    for &p in lines {
        let l = dual_line(p);
        svg.line(
            to_dual(Point::new(x0, l.at(x0))),
            to_dual(Point::new(x1, l.at(x1))),
            "#777",
            stroke,
            r#"clip-path="url(#window)""#,
        );
    }
    let radius = if crossings.len() > 2000 { 1.2 } else { 3.0 };
    for (c, level) in crossings.iter().filter(|(c, _)| c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1) {
        let t = if max_level == 0 { 0.0 } else { *level as f64 / max_level as f64 };
        svg.circle(to_dual(*c), radius, &viridis(t), "none");
    }
    svg.text((left, top + panel + 18.0), 12.0, "start", &format!("x from {x0:.4} to {x1:.4}"));
    if outside > 0 {
        svg.text(
            (left, top + panel + 36.0),
            12.0,
            "start",
            &format!("{outside} of {} crossings lie outside this window", crossings.len()),
        );
    }
    svg.text((left + panel, top + panel + 18.0), 12.0, "end", &format!("y from {y0:.4} to {y1:.4}"));
    // Level colour bar.
    let bar_x = left + panel + 15.0;
    for k in 0..50 {
        let t = k as f64 / 49.0;
        svg.rect(
            bar_x,
            top + panel - (k as f64 + 1.0) * panel / 50.0,
            14.0,
            panel / 50.0 + 0.5,
            &viridis(t),
            "none",
            0.0,
        );
    }
    svg.text((bar_x + 18.0, top + 10.0), 11.0, "start", &max_level.to_string());
    svg.text((bar_x + 18.0, top + panel), 11.0, "start", "0");
    svg.text((bar_x, top - 8.0), 11.0, "start", "level");

    // The primal points.
    let to_primal = |p: Point| (right_panel + p.x * panel, top + (1.0 - p.y) * panel);
    svg.text(
        (right_panel + panel / 2.0, 28.0),
        16.0,
        "middle",
        &format!("{} sample points in the pixel", points.len()),
    );
    svg.rect(right_panel, top, panel, panel, "#fafafa", "#444", 1.0);
    for &p in points {
        svg.circle(to_primal(p), 3.5, "#1f3b73", "white");
    }
    svg.finish()
}
