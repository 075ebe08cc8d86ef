//! The progressive sequence against the atlas (issue 13): `jaggies atlas progressive`.
//!
//! The library builds the sequence ([`jaggies::search::progressive`]) against references; here
//! the references are the atlas's values at every size from 1 to `N`, and the report sets the
//! sequence's prefixes beside the prefixes of the sequences renderers use progressively
//! (Owen-scrambled Sobol' and scrambled Halton, each the mean over [`BASELINE_SEEDS`] seeds, and
//! the unrandomised R2), each as the first `k` points of its `N`-point set.

use crate::atlas::embedded;
use jaggies::measures::Measure;
use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::search::progressive::{Progressive, Sequence};
use jaggies::{Error, Evaluator, Point};
use std::fmt::Write;

/// Seeds averaged for each randomised baseline.
pub const BASELINE_SEEDS: u64 = 8;

/// The baselines: sequences used progressively.
pub const BASELINES: [Kind; 3] = [Kind::Sobol, Kind::HaltonScrambled, Kind::R2];

/// The atlas's half-plane values at sizes `1..=n` (the copy built into the binary), or an
/// [`Error::InvalidArgument`] naming `n` when a size has no entry.
pub fn references(n: usize) -> Result<Vec<f64>, Error> {
    if n == 0 {
        return Err(Error::InvalidArgument { name: "n", message: "a sequence has at least one point".into() });
    }
    (1..=n)
        .map(|k| match embedded(Measure::HalfPlane, k) {
            Some(Ok(entry)) => Ok(entry.value),
            _ => Err(Error::InvalidArgument {
                name: "n",
                message: format!(
                    "a progressive sequence is measured against the atlas at every size up to n, and the atlas \
                     has no half-plane entry for {k} (it has every size from 1 to 64)"
                ),
            }),
        })
        .collect()
}

/// A sequence, its references and the baselines' prefix values.
#[derive(Clone, Debug)]
pub struct Report {
    /// How it was built.
    pub settings: Progressive,
    /// The sequence.
    pub sequence: Sequence,
    /// The atlas's value at each size.
    pub references: Vec<f64>,
    /// Per baseline: the (mean) exact value of each prefix.
    pub baselines: Vec<(String, Vec<f64>)>,
}

/// Builds the sequence of `n` points against the atlas and measures the baselines. Progress: `n
/// + moves` units for the sequence.
pub fn build(n: usize, settings: &Progressive, progress: &dyn Progress) -> Result<Report, Error> {
    let references = references(n)?;
    let sequence = settings.build(&references, progress)?;
    let mut evaluator = Evaluator::new();
    let mut baselines = Vec::new();
    for kind in BASELINES {
        let seeds = if kind.is_random() { BASELINE_SEEDS } else { 1 };
        let mut sums = vec![0.0; n];
        for seed in 0..seeds {
            let set = generate(kind, n, seed)?;
            for (k, sum) in sums.iter_mut().enumerate() {
                *sum += evaluator.evaluate(&jaggies::SampleSet::new(set.points()[..=k].to_vec())?).value;
            }
        }
        let name = if kind.is_random() { format!("{kind} (mean)") } else { kind.name().to_string() };
        baselines.push((name, sums.into_iter().map(|s| s / seeds as f64).collect()));
    }
    Ok(Report { settings: settings.clone(), sequence, references, baselines })
}

/// The largest ratio and where (the first `k` attaining it), and the mean ratio.
pub fn worst_and_mean(values: &[f64], references: &[f64]) -> (f64, usize, f64) {
    let ratios: Vec<f64> = values.iter().zip(references).map(|(v, r)| v / r).collect();
    let (mut worst, mut at) = (0.0, 1);
    for (k, &r) in ratios.iter().enumerate() {
        if r > worst {
            (worst, at) = (r, k + 1);
        }
    }
    (worst, at, ratios.iter().sum::<f64>() / ratios.len() as f64)
}

impl Report {
    /// The sequence as a sample-set file: a header with its settings and every prefix's value,
    /// then the points in order.
    pub fn text(&self, command: &str) -> String {
        let n = self.sequence.points.len();
        let (worst, at, mean) = worst_and_mean(&self.sequence.prefix_values, &self.references);
        let mut header = format!(
            "jaggies progressive sequence: {n} points, every prefix against the atlas\ncommand: {command}\n\
             worst prefix: {worst:.4} times the atlas, at k = {at}; mean ratio {mean:.4}\n\
             prefix k: exact D of the first k points (atlas value at k, ratio)\n"
        );
        for (k, (v, r)) in self.sequence.prefix_values.iter().zip(&self.references).enumerate() {
            let _ = writeln!(header, "prefix {}: {v} ({r}, {:.4})", k + 1, v / r);
        }
        jaggies::text::format_points(&self.sequence.points, Some(header.trim_end()))
    }

    /// docs/progressive.md: the method, the summary against the baselines and every prefix.
    pub fn markdown(&self, command: &str, stem: &str) -> String {
        let n = self.sequence.points.len();
        let mut md = String::new();
        let _ = writeln!(md, "# A progressive sequence: {n} points, every prefix against the atlas\n");
        let _ = writeln!(md, "Generated by `{command}`.\n");
        let _ = writeln!(
            md,
            "One ordering of {n} points for renderers that add samples until a pixel converges: its first `k` \
             points, for every `k`, against the atlas's best known `k`-point set. The sequence is grown one \
             point at a time (the best of {} uniform candidates for the exact half-plane D of the prefix, \
             polished by a pattern search), then {} single-point moves anneal the worst prefix's ratio to the \
             atlas (three moves in four on a point of the worst prefix; the best sequence seen is kept). Every value below is exact, correctly \
             rounded, and recomputed from the points written. The baselines are the first `k` points of their \
             {n}-point sets, as a progressive renderer uses them (randomised ones: the mean over {} seeds).\n",
            self.settings.candidates, self.settings.moves, BASELINE_SEEDS
        );
        let _ = writeln!(md, "![prefix D against k]({stem}.png)\n");
        let _ = writeln!(md, "| sequence | worst prefix / atlas | at k | mean prefix / atlas |");
        let _ = writeln!(md, "|---|---:|---:|---:|");
        let mut rows = vec![("progressive (this)".to_string(), self.sequence.prefix_values.clone())];
        rows.extend(self.baselines.iter().cloned());
        for (name, values) in &rows {
            let (worst, at, mean) = worst_and_mean(values, &self.references);
            let _ = writeln!(md, "| {name} | {worst:.3} | {at} | {mean:.3} |");
        }
        let _ = writeln!(md, "\nEvery prefix (D of the first k points; ratio to the atlas in brackets):\n");
        let names: Vec<&str> = rows.iter().map(|(name, _)| name.as_str()).collect();
        let _ = writeln!(md, "| k | atlas | {} |", names.join(" | "));
        let _ = writeln!(md, "|---:|---:|{}", "---:|".repeat(rows.len()));
        for k in 0..n {
            let cells: Vec<String> = rows
                .iter()
                .map(|(_, values)| format!("{:.5} ({:.3})", values[k], values[k] / self.references[k]))
                .collect();
            let _ = writeln!(md, "| {} | {:.5} | {} |", k + 1, self.references[k], cells.join(" | "));
        }
        md
    }

    /// Prefix D against k, log-log: the atlas, the sequence and the baselines.
    pub fn plot(&self, format: crate::figures::painter::Format) -> Vec<u8> {
        use crate::figures::canvas::Rgb;
        use crate::figures::loglog::{self, Series, PALETTE};
        let series_of = |values: &[f64]| values.iter().enumerate().map(|(k, &v)| ((k + 1) as f64, v)).collect();
        let mut series = vec![
            Series {
                name: "atlas".into(),
                points: series_of(&self.references),
                colour: Rgb::hex(PALETTE[0]),
                dashed: false,
            },
            Series {
                name: "progressive".into(),
                points: series_of(&self.sequence.prefix_values),
                colour: Rgb::hex(PALETTE[1]),
                dashed: false,
            },
        ];
        for (k, (name, values)) in self.baselines.iter().enumerate() {
            series.push(Series {
                name: name.clone(),
                points: series_of(values),
                colour: Rgb::hex(PALETTE[(k + 2) % PALETTE.len()]),
                dashed: true,
            });
        }
        crate::figures::painter::draw_figure(format, loglog::WIDTH + 260.0, loglog::HEIGHT, |p| {
            loglog::draw(p, "prefixes of progressive sequences: D of the first k points", "halfplane", &series)
        })
    }

    /// The points of the sequence.
    pub fn points(&self) -> &[Point] {
        &self.sequence.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use jaggies::discrepancy::brute;
    use jaggies::Quiet;

    #[test]
    fn the_references_are_the_atlas_and_sizes_past_it_are_refused() {
        let refs = references(4).unwrap();
        assert_eq!(refs[3], 0.25, "the 2 × 2 grid");
        let e = references(65).unwrap_err().to_string();
        assert!(e.starts_with("n: ") && e.contains("no half-plane entry for 65"), "{e}");
        assert_eq!(references(0).unwrap_err().to_string(), "n: a sequence has at least one point");
    }

    #[test]
    fn the_report_recounts_every_prefix_and_the_baselines_are_prefixes_of_their_sets() {
        let settings = Progressive { candidates: 4, moves: 40, seed: 2 };
        let report = build(10, &settings, &Quiet).unwrap();
        for k in 1..=10 {
            let prefix = jaggies::SampleSet::new(report.points()[..k].to_vec()).unwrap();
            assert_eq!(report.sequence.prefix_values[k - 1], brute::discrepancy(&prefix).value);
        }
        let r2 = &report.baselines.iter().find(|(name, _)| name == "r2").unwrap().1;
        let set = generate(Kind::R2, 10, 0).unwrap();
        let prefix = jaggies::SampleSet::new(set.points()[..6].to_vec()).unwrap();
        assert_eq!(r2[5], brute::discrepancy(&prefix).value);
        // The text is a sample set whose points are the sequence's.
        let text = report.text("test");
        let parsed: jaggies::SampleSet = text.parse().unwrap();
        assert_eq!(parsed.points(), report.points());
        assert!(report.markdown("test", "progressive").contains("| 10 |"));
    }
}
