//! Writing results: files atomically (a temporary file in the same directory, then a rename, so a
//! failed run never leaves a partial file), and the JSON forms of library results.

use crate::error::{internal, Result};
use jaggies::discrepancy::{Discrepancy, Side, Through};
use jaggies::Point;
use serde_json::{json, Value};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let directory = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| internal(format!("{}: not a file name", path.display())))?
        .to_string_lossy();
    let temporary = directory.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        crate::error::input(format!("{}: cannot write: {e}", path.display()))
    })
}

/// The process's peak resident memory, where the system tells it (Linux: `VmHWM`).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

pub fn point_json(p: Point) -> Value {
    json!([p.x, p.y])
}

pub fn points_json(points: &[Point]) -> Value {
    Value::Array(points.iter().map(|&p| point_json(p)).collect())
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

/// A size in bytes: a number, optionally with K, M, G or T (powers of 1024), optionally followed by
/// `B` or `iB`.
pub fn parse_bytes(s: &str) -> std::result::Result<usize, String> {
    let t = s.trim();
    let t = t.strip_suffix("iB").or_else(|| t.strip_suffix('B')).unwrap_or(t);
    let (digits, shift) = match t.chars().last() {
        Some('K') | Some('k') => (&t[..t.len() - 1], 10),
        Some('M') | Some('m') => (&t[..t.len() - 1], 20),
        Some('G') | Some('g') => (&t[..t.len() - 1], 30),
        Some('T') | Some('t') => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let value: f64 = digits.trim().parse().map_err(|_| format!("'{s}' is not a size such as 512M or 4G"))?;
    if !(value.is_finite() && value >= 0.0) {
        return Err(format!("'{s}' is not a size such as 512M or 4G"));
    }
    Ok((value * (1u64 << shift) as f64) as usize)
}
