//! How well each measure predicts the pixel errors a pattern makes on straight edges.
//!
//! # Design note
//!
//! *What.* For every generator (a few seeds of the random ones), best-of-K and optimised sets, at
//! each size: the half-plane, random-edge and star discrepancies, and the errors measured on
//! random edges. An edge is a random line across a row of `PIXELS` pixels, drawn from the
//! motion-invariant measure on the lines meeting the row (θ uniform, offset uniform, rejected if
//! it misses the row); every pixel it crosses uses the same pattern and makes the error
//! `|area − count/n|` of the edge's side (area constructed, count decided by `orient2d`). Over
//! `edges` edges, the largest error and the RMS error.
//!
//! *What should come out.* A pixel crossed by a line of the invariant measure on the row sees a
//! line of the invariant measure on the pixel, so the RMS error is `D_RE` in expectation (its
//! sampling error aside), and every error is at most the half-plane discrepancy, its supremum. The
//! report checks both and gives Spearman's rank correlation of each measure with each error over
//! the patterns of a size.
//!
//! *Determinism.* Edge `e` is drawn from `hash(seed, e)`; patterns from their seeds; errors are
//! summed per edge and the edges added in order, so the report is the same whatever the threads.

use crate::figures::canvas::Rgb;
use crate::figures::painter::{draw_figure, Anchor, Format, Painter};
use jaggies::construct::area_left_of;
use jaggies::discrepancy::Options;
use jaggies::measures::Measure;
use jaggies::predicates::{orient2d, Sign};
use jaggies::progress::Progress;
use jaggies::sampling::rng::{hash, Rng};
use jaggies::sampling::{generate, Kind};
use jaggies::search::{BestOf, Optimize};
use jaggies::text::format_significant;
use jaggies::{Error, Point, SampleSet};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// Pixels in the row an edge crosses.
pub const PIXELS: usize = 32;

/// The study's settings.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Study {
    /// Numbers of points.
    pub sizes: Vec<usize>,
    /// Seeds of each random generator (each is one pattern of the study).
    pub seeds: u64,
    /// Random edges across the row.
    pub edges: usize,
    /// K of best-of-K and the optimisers' evaluations.
    pub candidates: usize,
    /// Seed of the edges.
    pub seed: u64,
}

impl Default for Study {
    fn default() -> Study {
        Study { sizes: vec![16, 64, 256], seeds: 3, edges: 1000, candidates: 1000, seed: 0 }
    }
}

/// One pattern's measures and errors.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Entry {
    /// The pattern (`jittered #2`, `optimised for random-edge`, ...).
    pub pattern: String,
    /// Points.
    pub n: usize,
    /// The exact half-plane discrepancy.
    pub halfplane: f64,
    /// The random-edge discrepancy.
    pub random_edge: f64,
    /// The exact star discrepancy.
    pub star: f64,
    /// The largest pixel error over the edges.
    pub max_error: f64,
    /// The RMS pixel error over the edges.
    pub rms_error: f64,
    /// Pixel crossings measured.
    pub crossings: usize,
}

/// The study's results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The settings.
    pub settings: Study,
    /// Every pattern at every size.
    pub entries: Vec<Entry>,
}

/// Spearman's rank correlation of two samples (average ranks for ties).
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < order.len() {
            let mut j = i;
            while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
                j += 1;
            }
            for &k in &order[i..=j] {
                r[k] = (i + j) as f64 / 2.0;
            }
            i = j + 1;
        }
        r
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// A random edge across the row `[0, PIXELS] × [0, 1]`: `(u, r)` for the side `{x : x·u ≤ r}`.
fn edge(seed: u64, e: usize) -> ((f64, f64), f64) {
    let mut rng = Rng::new(hash(seed, &[0xed9e, e as u64]));
    let (cx, cy) = (PIXELS as f64 / 2.0, 0.5);
    let half_diagonal = (cx * cx + cy * cy).sqrt();
    loop {
        let theta = rng.unit() * std::f64::consts::TAU;
        let u = (theta.cos(), theta.sin());
        // Offsets about the row's centre, uniform on [−half diagonal, half diagonal].
        let r = cx * u.0 + cy * u.1 + half_diagonal * (2.0 * rng.unit() - 1.0);
        let corners = [0.0, PIXELS as f64 * u.0, u.1, PIXELS as f64 * u.0 + u.1];
        let (lo, hi) = corners.iter().fold((f64::MAX, f64::MIN), |(l, h), &c| (l.min(c), h.max(c)));
        if r > lo && r < hi {
            return (u, r);
        }
    }
}

/// The squared errors (and their largest) of `points` over the row's pixels for one edge.
fn edge_errors(points: &[Point], (u, r): ((f64, f64), f64)) -> (f64, f64, usize) {
    let n = points.len() as f64;
    let (mut sum, mut max, mut crossings) = (0.0, 0.0f64, 0);
    for i in 0..PIXELS {
        // In pixel i's own coordinates the side is {x : x·u ≤ r − i·u_x}.
        let local = r - i as f64 * u.0;
        let corners = [0.0, u.0, u.1, u.0 + u.1];
        let (lo, hi) = corners.iter().fold((f64::MAX, f64::MIN), |(l, h), &c| (l.min(c), h.max(c)));
        if !(local > lo && local < hi) {
            continue;
        }
        // Two points on the line; left of a → b is the other side, {x·u > r}, whose error is the
        // same (the line itself has measure zero).
        let a = Point::new(local * u.0, local * u.1);
        let b = Point::new(a.x + u.1, a.y - u.0);
        let area = area_left_of(a, b);
        let count = points.iter().filter(|&&p| orient2d(a, b, p) != Sign::Negative).count() as f64;
        let error = (area - count / n).abs();
        sum += error * error;
        max = max.max(error);
        crossings += 1;
    }
    (sum, max, crossings)
}

impl Study {
    /// Progress units: one per pattern measured.
    pub fn units(&self) -> u64 {
        (self.sizes.len() * self.patterns_per_size()) as u64
    }

    fn patterns_per_size(&self) -> usize {
        Kind::ALL.iter().map(|k| if k.is_random() { self.seeds as usize } else { 1 }).sum::<usize>() + 4
    }

    /// The patterns of one size: every generator, best-of-K, and sets optimised for each measure.
    fn patterns(&self, n: usize, progress: &dyn Progress) -> Result<Vec<(String, Vec<Point>)>, Error> {
        let mut sets = Vec::new();
        for kind in Kind::ALL {
            let seeds = if kind.is_random() { self.seeds } else { 1 };
            for s in 0..seeds {
                let name = if kind.is_random() { format!("{kind} #{s}") } else { kind.name().to_string() };
                sets.push((name, generate(kind, n, s)?.into_points()));
            }
        }
        let k = self.candidates;
        let best =
            BestOf { kind: Kind::Jittered, n, candidates: k, seed: 0, threads: None, measure: Measure::HalfPlane };
        sets.push((format!("best of {k} jittered"), best.run(progress)?.points));
        let start = generate(Kind::Jittered, n, 0)?;
        for measure in [Measure::HalfPlane, Measure::RandomEdge, Measure::Star] {
            let optimize = Optimize {
                evaluations: k,
                seed: 0,
                threads: None,
                measure,
                symmetry: jaggies::search::Symmetry::None,
                refinement: 0,
            };
            sets.push((format!("optimised for {measure}"), optimize.run(&start, progress)?.points));
        }
        Ok(sets)
    }

    /// Runs the study, reporting each pattern measured (and the searches' evaluations).
    pub fn run(&self, progress: &dyn Progress) -> Result<Report, Error> {
        if self.sizes.is_empty()
            || self.sizes.contains(&0)
            || self.edges == 0
            || self.seeds == 0
            || self.candidates == 0
        {
            return Err(Error::InvalidArgument {
                name: "sizes, seeds, edges and candidates",
                message: "must be positive".into(),
            });
        }
        let edges: Vec<_> = (0..self.edges).map(|e| edge(self.seed, e)).collect();
        let mut entries = Vec::new();
        for &n in &self.sizes {
            let sets = self.patterns(n, &|_| true)?;
            let measured: Vec<Entry> = sets
                .into_par_iter()
                .map(|(pattern, points)| -> Result<Entry, Error> {
                    let set = SampleSet::new(points).expect("generated and optimised sets are sample sets");
                    let value = |m| jaggies::measure(&set, m, &Options::default(), &jaggies::Quiet).map(|r| r.value());
                    let per_edge: Vec<(f64, f64, usize)> =
                        edges.iter().map(|&e| edge_errors(set.points(), e)).collect();
                    let (mut sum, mut max, mut crossings) = (0.0, 0.0f64, 0);
                    for (s, m, c) in per_edge {
                        sum += s;
                        max = max.max(m);
                        crossings += c;
                    }
                    if !progress.advance(1) {
                        return Err(Error::Cancelled);
                    }
                    Ok(Entry {
                        pattern,
                        n,
                        halfplane: value(Measure::HalfPlane)?,
                        random_edge: value(Measure::RandomEdge)?,
                        star: value(Measure::Star)?,
                        max_error: max,
                        rms_error: (sum / crossings as f64).sqrt(),
                        crossings,
                    })
                })
                .collect::<Result<_, _>>()?;
            entries.extend(measured);
        }
        Ok(Report { settings: self.clone(), entries })
    }
}

/// A named number of an entry.
type Column = (&'static str, fn(&Entry) -> f64);

/// The three measures and two errors, by name, of an entry.
const MEASURES: [Column; 3] =
    [("half-plane D", |e| e.halfplane), ("random-edge D", |e| e.random_edge), ("star D", |e| e.star)];
const ERRORS: [Column; 2] = [("max error", |e| e.max_error), ("RMS error", |e| e.rms_error)];

impl Report {
    fn of_size(&self, n: usize) -> Vec<&Entry> {
        self.entries.iter().filter(|e| e.n == n).collect()
    }

    /// Spearman's correlation of each measure with each error, per size: `[size][measure][error]`.
    pub fn correlations(&self) -> Vec<[[f64; 2]; 3]> {
        self.settings
            .sizes
            .iter()
            .map(|&n| {
                let entries = self.of_size(n);
                MEASURES.map(|(_, m)| {
                    ERRORS.map(|(_, e)| {
                        let a: Vec<f64> = entries.iter().map(|x| m(x)).collect();
                        let b: Vec<f64> = entries.iter().map(|x| e(x)).collect();
                        spearman(&a, &b)
                    })
                })
            })
            .collect()
    }

    /// The report as Markdown: the claims checked, the correlations, the plot, every entry.
    pub fn markdown(&self, command: &str, plot: &str) -> String {
        let mut md = String::new();
        let s = &self.settings;
        let _ = writeln!(md, "# Which measure predicts the error on edges?\n");
        let _ = writeln!(
            md,
            "Generated by `{command}`. For every generator ({} seeds of each random one), best-of-{} jittered and sets \
             optimised from one jittered set for each measure ({} evaluations), at n = {}: the exact half-plane \
             discrepancy, the random-edge discrepancy `D_RE`, the exact star discrepancy, and the pixel errors on {} random \
             edges, each a line across a row of {PIXELS} pixels drawn from the motion-invariant measure (every pixel uses the \
             same pattern; exact coverage against the fraction of samples). Definitions: \
             [measures-definitions.md](measures-definitions.md).\n",
            s.seeds,
            s.candidates,
            s.candidates,
            s.sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", "),
            s.edges
        );
        let _ = writeln!(md, "## The two claims\n");
        for &n in &s.sizes {
            let entries = self.of_size(n);
            let bounded = entries.iter().filter(|e| e.max_error <= e.halfplane).count();
            let ratios: Vec<f64> = entries.iter().map(|e| e.rms_error / e.random_edge).collect();
            let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
            let (lo, hi) = ratios.iter().fold((f64::MAX, f64::MIN), |(l, h), &r| (l.min(r), h.max(r)));
            let _ = writeln!(
                md,
                "- n = {n}: the half-plane discrepancy bounds the largest error for {bounded} of {} patterns; \
                 RMS error / `D_RE` is {} on average ({}–{}).",
                entries.len(),
                format_significant(mean, 3),
                format_significant(lo, 3),
                format_significant(hi, 3)
            );
        }
        let _ = writeln!(md, "\n## Rank correlation (Spearman) over the patterns of each size\n");
        let _ = writeln!(md, "| n | measure | with max error | with RMS error |\n|---:|---|---:|---:|");
        for (&n, table) in s.sizes.iter().zip(self.correlations()) {
            for (i, (name, _)) in MEASURES.iter().enumerate() {
                let _ = writeln!(md, "| {n} | {name} | {:.3} | {:.3} |", table[i][0], table[i][1]);
            }
        }
        let _ = writeln!(md, "\n![each measure against each error, log-log]({plot})\n");
        let _ = writeln!(md, "## Where each measure predicts, and where it fails\n");
        let _ = writeln!(
            md,
            "A measure *predicts* an error at a size when its rank correlation with it is at least 0.9, and *fails* below \
             0.7 (rank correlations over the patterns above):\n"
        );
        let table = self.correlations();
        for (i, (name, _)) in MEASURES.iter().enumerate() {
            for (j, (error, _)) in ERRORS.iter().enumerate() {
                let values: Vec<f64> = table.iter().map(|t| t[i][j]).collect();
                let at = |pred: &dyn Fn(f64) -> bool| -> Vec<String> {
                    s.sizes
                        .iter()
                        .zip(&values)
                        .filter(|(_, &v)| pred(v))
                        .map(|(n, v)| format!("n = {n} ({v:.3})"))
                        .collect()
                };
                let (good, bad) = (at(&|v| v >= 0.9), at(&|v| v < 0.7));
                let verdict = match (good.is_empty(), bad.is_empty()) {
                    (false, true) if good.len() == s.sizes.len() => {
                        format!("predicts it at every size ({})", good.join(", "))
                    }
                    (_, false) if bad.len() == s.sizes.len() => {
                        format!("**fails** to predict it at every size ({})", bad.join(", "))
                    }
                    _ => {
                        let mut parts = Vec::new();
                        if !good.is_empty() {
                            parts.push(format!("predicts it at {}", good.join(", ")));
                        }
                        if !bad.is_empty() {
                            parts.push(format!("**fails** at {}", bad.join(", ")));
                        }
                        if parts.is_empty() {
                            parts.push(format!(
                                "predicts it only roughly ({})",
                                values.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(", ")
                            ));
                        }
                        parts.join("; ")
                    }
                };
                let _ = writeln!(md, "- {name} and the {error}: {verdict}.");
            }
        }
        md.push('\n');
        let _ = writeln!(md, "## Every pattern\n");
        let _ = writeln!(md, "| n | pattern | half-plane D | random-edge D | star D | max error | RMS error |");
        let _ = writeln!(md, "|---:|---|---:|---:|---:|---:|---:|");
        for e in &self.entries {
            let f = |v: f64| format_significant(v, 4);
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} |",
                e.n,
                e.pattern,
                f(e.halfplane),
                f(e.random_edge),
                f(e.star),
                f(e.max_error),
                f(e.rms_error)
            );
        }
        md
    }

    /// The scatter plots: each measure (columns) against each error (rows), log-log, by size.
    pub fn plot(&self, format: Format) -> Vec<u8> {
        let (panel, gap, left, top) = (300.0, 70.0, 80.0, 60.0);
        let width = left + 3.0 * panel + 2.0 * gap + 200.0;
        let height = top + 2.0 * panel + gap + 60.0;
        draw_figure(format, width, height, |p| {
            p.rect(0.0, 0.0, width, height, Rgb::WHITE);
            p.text(
                (width / 2.0, 28.0),
                17.0,
                Anchor::Middle,
                Rgb::BLACK,
                "pixel errors on random edges against each measure",
            );
            let colours = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4"];
            for (row, (error_name, error)) in ERRORS.iter().enumerate() {
                for (col, (measure_name, measure)) in MEASURES.iter().enumerate() {
                    let x0 = left + col as f64 * (panel + gap);
                    let y0 = top + row as f64 * (panel + gap);
                    let points: Vec<(f64, f64, usize)> = self
                        .entries
                        .iter()
                        .map(|e| {
                            (measure(e), error(e), self.settings.sizes.iter().position(|&n| n == e.n).unwrap_or(0))
                        })
                        .collect();
                    scatter(p, (x0, y0, panel), &points, &colours, measure_name, error_name);
                }
            }
            let (lx, mut ly) = (left + 3.0 * panel + 2.0 * gap + 20.0, top + 10.0);
            for (i, n) in self.settings.sizes.iter().enumerate() {
                p.disc((lx, ly), 4.0, Rgb::hex(colours[i % colours.len()]));
                p.text((lx + 12.0, ly), 13.0, Anchor::Start, Rgb::BLACK, &format!("n = {n}"));
                ly += 22.0;
            }
            p.line((lx - 6.0, ly + 6.0), (lx + 18.0, ly + 6.0), Rgb::GREY, 1.0, true);
            p.text((lx + 24.0, ly + 6.0), 12.0, Anchor::Start, Rgb::GREY, "error = measure");
        })
    }
}

/// One log-log scatter panel with the diagonal `error = measure`.
fn scatter(
    p: &mut dyn Painter,
    (x0, y0, size): (f64, f64, f64),
    points: &[(f64, f64, usize)],
    colours: &[&str],
    x_label: &str,
    y_label: &str,
) {
    let positive: Vec<&(f64, f64, usize)> = points.iter().filter(|q| q.0 > 0.0 && q.1 > 0.0).collect();
    let lo = positive.iter().map(|q| q.0.min(q.1)).fold(f64::MAX, f64::min).log10().floor();
    let hi = positive.iter().map(|q| q.0.max(q.1)).fold(f64::MIN, f64::max).log10().ceil();
    let to = |x: f64, y: f64| (x0 + (x.log10() - lo) / (hi - lo) * size, y0 + (hi - y.log10()) / (hi - lo) * size);
    for e in (lo as i32)..=(hi as i32) {
        let v = 10f64.powi(e);
        let (x, _) = to(v, v);
        let (_, y) = to(v, v);
        p.line((x, y0), (x, y0 + size), Rgb(235, 235, 235), 1.0, false);
        p.line((x0, y), (x0 + size, y), Rgb(235, 235, 235), 1.0, false);
        p.text((x, y0 + size + 15.0), 11.0, Anchor::Middle, Rgb::BLACK, &format!("1e{e}"));
        p.text((x0 - 6.0, y), 11.0, Anchor::End, Rgb::BLACK, &format!("1e{e}"));
    }
    p.line(to(10f64.powf(lo), 10f64.powf(lo)), to(10f64.powf(hi), 10f64.powf(hi)), Rgb::GREY, 1.0, true);
    for &&(x, y, size_index) in &positive {
        p.disc(to(x, y), 3.0, Rgb::hex(colours[size_index % colours.len()]));
    }
    p.frame(x0, y0, size, size, Rgb(60, 60, 60), 1.0);
    p.text((x0 + size / 2.0, y0 + size + 32.0), 13.0, Anchor::Middle, Rgb::BLACK, x_label);
    p.text((x0 + 4.0, y0 + 14.0), 13.0, Anchor::Start, Rgb::BLACK, y_label);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_is_one_for_monotone_and_minus_one_for_reversed() {
        let a = [1.0, 2.0, 3.0, 10.0];
        assert!((spearman(&a, &[0.1, 0.2, 0.5, 0.9]) - 1.0).abs() < 1e-12);
        assert!((spearman(&a, &[4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        // Ties share their average rank.
        assert!((spearman(&[1.0, 1.0, 2.0], &[1.0, 1.0, 2.0]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn an_edge_through_the_middle_of_every_pixel_is_measured_in_each() {
        // The horizontal line y = 1/2 (u = (0, 1), r = 1/2) crosses all the pixels; with the
        // 2 × 2 grid the lower side holds half the points in half the area: no error.
        let grid = [Point::new(0.25, 0.25), Point::new(0.75, 0.25), Point::new(0.25, 0.75), Point::new(0.75, 0.75)];
        let (sum, max, crossings) = edge_errors(&grid, ((0.0, 1.0), 0.5));
        assert_eq!(crossings, PIXELS);
        assert!(sum < 1e-30 && max < 1e-15);
        // At y = 0.3 the side y ≤ 0.3 holds 2 of 4 points in 0.3 of the area: error 0.2 each.
        let (sum, max, _) = edge_errors(&grid, ((0.0, 1.0), 0.3));
        assert!((max - 0.2).abs() < 1e-12 && (sum - PIXELS as f64 * 0.04).abs() < 1e-9);
    }
}
