//! The JSON forms of library results.

use jaggies::discrepancy::{Discrepancy, Side, Through};
use jaggies::Point;
use serde_json::{json, Value};

pub fn point_json(p: Point) -> Value {
    json!([p.x, p.y])
}

/// The witness of a discrepancy as JSON: the two exact points of its line, which side, open or
/// closed, the area and the count.
pub fn witness_json(d: &Discrepancy) -> Value {
    let w = &d.witness;
    let kind = |k: Through| match k {
        Through::Sample => "sample",
        Through::Boundary => "boundary",
    };
    let side = match w.side {
        Side::Left => "left",
        Side::Right => "right",
    };
    json!({
        "through": [point_json(w.through[0]), point_json(w.through[1])],
        "through_kinds": [kind(w.kinds[0]), kind(w.kinds[1])],
        "side": side,
        "closed": w.closed,
        "area": w.area,
        "count": w.count,
        "description": format!(
            "the {} half-plane {} of the directed line from ({}, {}) to ({}, {}): {} of {} points, area {}",
            if w.closed { "closed" } else { "open" },
            side,
            w.through[0].x, w.through[0].y, w.through[1].x, w.through[1].y,
            w.count, d.n, w.area
        ),
    })
}
