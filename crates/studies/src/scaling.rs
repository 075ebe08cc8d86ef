//! How the exact half-plane discrepancy falls with n: `D` and `c = D·n^(3/4)` of several generators
//! at powers of two, and the time the exact computation takes on one thread and on all of them.
//!
//! # Design note
//!
//! *What.* For each generator and each `n = 2^k`, one set (seed 0): its exact discrepancy, the
//! constant `c(n) = D·n^(3/4)` (the optimum falls as `n^(-3/4)`, so a generator whose `c` grows
//! falls slower), and the wall time of the angular sweep on one thread and on every thread of
//! the pool, measured one after the other on the same set. Values are exact and deterministic;
//! times are the machine's.
//!
//! *The floor.* Against each size's one-thread times stands the cost of the least any exact method
//! over the same candidate lines must do: one exact orientation test ([`orient2d`]) per pair of
//! points, as a tight loop on the random set, timed in the same run ([`orientation_floor`]). The
//! angular sweep visits each pair twice (once from each end) and sorts; the ratio says what that
//! costs.
//!
//! *Cost.* The sweeps are `O(n² log n)`: 2^17 points take minutes on two threads. The one-thread
//! runs and the floor are optional past an exponent (`one_thread_up_to`), and progress is reported
//! in units of `n` per centre swept, so an estimate of the time left follows the work.

use crate::figures::canvas::Rgb;
use crate::figures::loglog::{self, Series, PALETTE};
use crate::figures::painter::{draw_figure, Format};
use jaggies::discrepancy::{discrepancy_with, Options};
use jaggies::predicates::orient2d;
use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::text::format_significant;
use jaggies::Error;
use jaggies::Point as SamplePoint;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::time::Instant;

/// The generators the study follows.
pub const KINDS: [Kind; 6] = [Kind::Grid, Kind::Random, Kind::Jittered, Kind::Cmj, Kind::Sobol, Kind::Halton];

/// One generator at one size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The generator.
    pub kind: String,
    /// Points.
    pub n: usize,
    /// The exact half-plane discrepancy.
    pub discrepancy: f64,
    /// `D·n^(3/4)`.
    pub c: f64,
    /// Seconds on one thread (`None` past the study's `one_thread_up_to`).
    pub seconds_one_thread: Option<f64>,
    /// Seconds on all the pool's threads.
    pub seconds_all_threads: f64,
}

/// The study's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// The sizes' exponents: `n = 2^k`.
    pub exponents: Vec<u32>,
    /// The threads of "all threads".
    pub threads: usize,
    /// Every generator at every size.
    pub points: Vec<Point>,
    /// The orientation floor at each size with one-thread times.
    pub floors: Vec<Floor>,
}

/// One exact orientation test per pair of points, timed on one thread: the least work of any exact
/// method over the `n(n − 1)/2` candidate lines through two points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Floor {
    /// Points.
    pub n: usize,
    /// Seconds for every pair.
    pub seconds: f64,
    /// Nanoseconds per pair.
    pub nanoseconds_per_pair: f64,
}

/// Pairs of `n` points: the candidate lines through two of them.
fn pairs(n: usize) -> f64 {
    n as f64 * (n as f64 - 1.0) / 2.0
}

/// The floor's loop: for every pair `i < j`, the exact orientation of `(pᵢ, pⱼ, (½, ½))`; returns the
/// sum of the signs so that no test can be skipped.
pub fn orientation_floor(points: &[SamplePoint]) -> i64 {
    let reference = SamplePoint::new(0.5, 0.5);
    let mut sum = 0i64;
    for (i, &a) in points.iter().enumerate() {
        for &b in &points[i + 1..] {
            sum += orient2d(a, b, reference) as i64 - 1;
        }
    }
    sum
}

/// Runs the study for `n = 2^k`, `k` in `exponents`, with one-thread times and the floor for
/// `k ≤ one_thread_up_to`, reporting [`Scaling::units`] to `progress` (and stopping when it asks).
pub fn run(exponents: &[u32], one_thread_up_to: u32, progress: &dyn Progress) -> Result<Scaling, Error> {
    if exponents.is_empty() || exponents.iter().any(|&k| k > 24) {
        return Err(Error::InvalidArgument { name: "exponents", message: "a list of exponents from 0 to 24".into() });
    }
    let mut points = Vec::new();
    let mut floors = Vec::new();
    for &k in exponents {
        let n = 1usize << k;
        let one_thread = k <= one_thread_up_to;
        // Each centre's sweep costs about n: its units are n per point of weight.
        let per_centre = |units: u64| progress.advance(units * n as u64);
        for kind in KINDS {
            let set = generate(kind, n, 0)?;
            let timed = |threads: Option<usize>| -> Result<(f64, f64), Error> {
                let start = Instant::now();
                let d = discrepancy_with(&set, &Options { threads, ..Options::default() }, &per_centre)?;
                Ok((d.value, start.elapsed().as_secs_f64()))
            };
            let (value, all) = timed(None)?;
            let one = if one_thread {
                let (again, one) = timed(Some(1))?;
                assert_eq!(value, again, "the number of threads changes nothing");
                Some(one)
            } else {
                None
            };
            points.push(Point {
                kind: kind.name().into(),
                n,
                discrepancy: value,
                c: value * (n as f64).powf(0.75),
                seconds_one_thread: one,
                seconds_all_threads: all,
            });
        }
        if one_thread {
            let set = generate(Kind::Random, n, 0)?;
            let start = Instant::now();
            std::hint::black_box(orientation_floor(std::hint::black_box(set.points())));
            let seconds = start.elapsed().as_secs_f64();
            floors.push(Floor { n, seconds, nanoseconds_per_pair: seconds / pairs(n) * 1e9 });
        }
    }
    Ok(Scaling { exponents: exponents.to_vec(), threads: rayon::current_num_threads(), points, floors })
}

impl Scaling {
    /// The units [`run`] reports: `n` per point of each sweep (the all-threads sweep, and the
    /// one-thread sweep up to `one_thread_up_to`).
    pub fn units(exponents: &[u32], one_thread_up_to: u32) -> u64 {
        let sweeps = |k: u32| if k <= one_thread_up_to { 2 } else { 1 };
        exponents.iter().map(|&k| (1u64 << (2 * k)) * KINDS.len() as u64 * sweeps(k)).sum()
    }

    /// The report as Markdown.
    pub fn markdown(&self, command: &str, plot: &str) -> String {
        let mut md = String::new();
        let _ = writeln!(md, "# The exact half-plane discrepancy at large n\n");
        let _ = writeln!(
            md,
            "Generated by `{command}`. One set per generator and size (seed 0), its exact half-plane discrepancy `D`, \
             the constant `c = D·n^(3/4)` (the optimal rate is `n^(-3/4)`: a generator whose `c` grows falls slower), and \
             the time of the exact angular sweep on one thread and on {} threads, one after the other on the same set.\n",
            self.threads
        );
        let _ = writeln!(md, "![D against n, log-log]({plot})\n");
        let _ = writeln!(md, "## c = D·n^(3/4)\n");
        let sizes: Vec<usize> = self.exponents.iter().map(|&k| 1usize << k).collect();
        let _ = writeln!(md, "| generator |{}", sizes.iter().map(|n| format!(" n = {n} |")).collect::<String>());
        let _ = writeln!(md, "|---|{}", "---:|".repeat(sizes.len()));
        for kind in KINDS {
            let _ = write!(md, "| {kind} |");
            for &n in &sizes {
                let p = self.points.iter().find(|p| p.kind == kind.name() && p.n == n).expect("every cell");
                let _ = write!(md, " {} |", format_significant(p.c, 3));
            }
            md.push('\n');
        }
        let _ = writeln!(md, "\n## Every set\n");
        let _ = writeln!(
            md,
            "`ns / line` is the one-thread time per candidate line through two points (`n(n − 1)/2` of them); \
             `× floor` divides it by the orientation floor's time per pair at the same `n`, measured in the same run \
             (one exact orientation test per pair of points, a tight loop on one thread).\n"
        );
        let _ = writeln!(
            md,
            "| generator | n | D | c | seconds, 1 thread | seconds, {} threads | ns / line | × floor |",
            self.threads
        );
        let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|");
        for p in &self.points {
            let floor = self.floors.iter().find(|f| f.n == p.n);
            let per_line = p.seconds_one_thread.map(|s| s / pairs(p.n) * 1e9);
            let dash = || "—".to_string();
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {:.3} | {} | {} |",
                p.kind,
                p.n,
                format_significant(p.discrepancy, 5),
                format_significant(p.c, 4),
                p.seconds_one_thread.map_or_else(dash, |s| format!("{s:.3}")),
                p.seconds_all_threads,
                per_line.map_or_else(dash, |ns| format!("{ns:.2}")),
                per_line.zip(floor).map_or_else(dash, |(ns, f)| format!("{:.1}", ns / f.nanoseconds_per_pair)),
            );
        }
        md.push_str(&self.cost_model());
        if !self.floors.is_empty() {
            let _ = writeln!(md, "\n## The orientation floor\n");
            let _ = writeln!(md, "| n | seconds | ns per pair |");
            let _ = writeln!(md, "|---:|---:|---:|");
            for f in &self.floors {
                let _ = writeln!(md, "| {} | {:.3} | {:.2} |", f.n, f.seconds, f.nanoseconds_per_pair);
            }
        }
        md
    }

    /// The cost model for 10⁶ and 10⁷ points: the constant of `n² log₂ n` from the largest random
    /// set measured on all threads, in core-seconds, and what it predicts on `k` workers.
    fn cost_model(&self) -> String {
        let mut md = String::new();
        let Some(largest) = self.points.iter().filter(|p| p.kind == "random").max_by_key(|p| p.n) else {
            return md;
        };
        let work = |n: f64| n * n * n.log2();
        let core_seconds = largest.seconds_all_threads * self.threads as f64;
        let constant = core_seconds / work(largest.n as f64);
        let _ = writeln!(md, "\n## Cost model\n");
        let _ = writeln!(
            md,
            "The sweep is `O(n² log n)` and splits by centres with nothing shared but the points, so the work is \
             `κ·n²·log₂ n` core-seconds over any number of cores. From the largest random set here (n = {}, {:.1} s on \
             {} threads, {:.0} core-seconds): κ = {:.3e} core-seconds. Memory is `O(n)`: the points, their \
             weights and the count fractions shared (about 28 bytes per point), and per thread two 8-byte \
             buffers of the order and the counting sort's counts and the centre bound's 4-byte keys (about 28 bytes \
             per point), and the bound's counts by direction range (16 bytes per range; about `32/D` ranges, at most \
             two to four times the points: under a megabyte for random points at 10⁶, up to 16 MB for low-discrepancy sets). The \
             points go to each \
             worker once (16 bytes per point); a task's result is a few lines.\n",
            largest.n, largest.seconds_all_threads, self.threads, core_seconds, constant
        );
        let _ =
            writeln!(md, "| n | core-hours | 1 core | 2 cores | 64 cores | 1,024 cores | memory per thread | shared |");
        let _ = writeln!(md, "|---:|---:|---:|---:|---:|---:|---:|---:|");
        let duration = |seconds: f64| {
            if seconds < 120.0 {
                format!("{seconds:.0} s")
            } else if seconds < 7200.0 {
                format!("{:.0} min", seconds / 60.0)
            } else if seconds < 2.0 * 86400.0 {
                format!("{:.1} h", seconds / 3600.0)
            } else {
                format!("{:.1} days", seconds / 86400.0)
            }
        };
        for n in [1e6f64, 1e7] {
            let seconds = constant * work(n);
            let _ = writeln!(
                md,
                "| {} | {:.1} | {} | {} | {} | {} | {:.0} MB | {:.0} MB |",
                if n == 1e6 { "10⁶" } else { "10⁷" },
                seconds / 3600.0,
                duration(seconds),
                duration(seconds / 2.0),
                duration(seconds / 64.0),
                duration(seconds / 1024.0),
                28.0 * n / 1e6,
                28.0 * n / 1e6
            );
        }
        let _ = writeln!(
            md,
            "\nThe model assumes the per-line cost stays that of the largest set measured; past the second-level \
             cache it grew by about a quarter from 2^15 to 10^5 (docs/benchmarks.md), so read it as a lower bound."
        );
        md
    }

    /// `D` against n for every generator, log-log.
    pub fn plot(&self, format: Format) -> Vec<u8> {
        let series: Vec<Series> = KINDS
            .iter()
            .enumerate()
            .map(|(i, kind)| Series {
                name: kind.name().to_string(),
                points: self
                    .points
                    .iter()
                    .filter(|p| p.kind == kind.name())
                    .map(|p| (p.n as f64, p.discrepancy))
                    .collect(),
                colour: Rgb::hex(PALETTE[i % PALETTE.len()]),
                dashed: false,
            })
            .collect();
        draw_figure(format, loglog::WIDTH + 260.0, loglog::HEIGHT, |p| {
            loglog::draw(p, "exact half-plane discrepancy at large n (seed 0)", "halfplane", &series)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_is_the_library_s_and_c_is_d_times_n_to_the_three_quarters() {
        let s = run(&[4, 6], 4, &jaggies::Quiet).unwrap();
        assert!(s.points.iter().all(|p| p.seconds_one_thread.is_some() == (p.n == 16)));
        assert_eq!(s.floors.iter().map(|f| f.n).collect::<Vec<_>>(), [16]);
        assert_eq!(s.points.len(), 2 * KINDS.len());
        for p in &s.points {
            let kind: Kind = p.kind.parse().unwrap();
            let brute = jaggies::discrepancy::brute::discrepancy(&generate(kind, p.n, 0).unwrap());
            assert_eq!(p.discrepancy, brute.value, "{} {}", p.kind, p.n);
            assert_eq!(p.c, p.discrepancy * (p.n as f64).powf(0.75));
        }
        // The grid's D is 1/(2√n) for square n (the half-plane along a row of points).
        let grid = s.points.iter().find(|p| p.kind == "grid" && p.n == 16).unwrap();
        assert_eq!(grid.discrepancy, 0.125);
        assert!(run(&[], 24, &jaggies::Quiet).is_err() && run(&[30], 24, &jaggies::Quiet).is_err());
        let md = s.markdown("jaggies scaling", "scaling.png");
        assert!(md.contains("| grid |") && md.contains("n = 64"));
    }

    /// The floor's loop counts signs: on a known configuration its sum is an exact count.
    #[test]
    fn the_floor_tests_every_pair_exactly() {
        // Three points on the horizontal through the reference (their pairs are exactly
        // collinear with it), one above; the expected signs from the cross product, exact here.
        let p = |x, y| SamplePoint::new(x, y);
        let points = [p(0.1, 0.5), p(0.2, 0.5), p(0.9, 0.5), p(0.5, 0.9)];
        let expected: i64 = (0..4)
            .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
            .map(|(i, j)| {
                let (a, b) = (points[i], points[j]);
                let cross = (b.x - a.x) * (0.5 - a.y) - (b.y - a.y) * (0.5 - a.x);
                cross.signum() as i64 * (cross != 0.0) as i64
            })
            .sum();
        assert_eq!(orientation_floor(&points), expected);
    }
}
