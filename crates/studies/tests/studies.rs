//! The studies against independent evaluations: every cell of a comparison is the brute-force
//! discrepancy of the sets it names, a resolved pattern's discrepancy is the brute-force mean over
//! its sets, and in the demo no fixed pattern's pixel error on a straight edge exceeds its
//! discrepancy (which is what the discrepancy bounds). Thread counts change nothing; bad settings
//! and cancellation are typed errors.

use jaggies::discrepancy::brute;
use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::{Error, SampleSet};
use jaggies_render::render::PixelPatterns;
use jaggies_studies::compare::Comparison;
use jaggies_studies::demo::Demo;
use jaggies_studies::patterns::{PatternSpec, PerPixel, Sampling, POOL};
use std::sync::atomic::{AtomicU64, Ordering};

fn brute_value(set: &SampleSet) -> f64 {
    brute::discrepancy(set).value
}

fn small_comparison(threads: usize) -> Comparison {
    Comparison {
        sizes: vec![4, 9],
        seeds: 2,
        candidates: 6,
        search_seeds: 2,
        threads: Some(threads),
        measure: Default::default(),
    }
}

/// Stops the work after `after` units.
struct StopAfter {
    after: u64,
    done: AtomicU64,
}

impl Progress for StopAfter {
    fn advance(&self, units: u64) -> bool {
        self.done.fetch_add(units, Ordering::Relaxed) + units < self.after
    }
}

#[test]
fn every_generator_cell_is_the_brute_force_discrepancy_of_its_seeds() {
    let table = small_comparison(2).run(&jaggies::Quiet).unwrap();
    assert_eq!(table.settings.sizes, vec![4, 9]);
    let generators: Vec<_> = table.rows.iter().filter(|r| !r.searched).collect();
    assert_eq!(generators.len(), Kind::ALL.len());
    for row in generators {
        let kind: Kind = row.name.parse().unwrap();
        for (cell, &n) in row.cells.iter().zip(&table.settings.sizes) {
            let seeds = if kind.is_random() { 2 } else { 1 };
            let expected: Vec<f64> = (0..seeds).map(|s| brute_value(&generate(kind, n, s).unwrap())).collect();
            assert_eq!(cell.values, expected, "{kind} n = {n}");
        }
    }
    // The optimiser starting from the grid keeps the best set it has seen, the grid included.
    let grid = table.rows.iter().find(|r| r.name == "grid").unwrap();
    let optimised = table.rows.iter().find(|r| r.name.starts_with("optimised from grid")).unwrap();
    for (o, g) in optimised.cells.iter().zip(&grid.cells) {
        assert!(o.max() <= g.values[0], "{} > {}", o.max(), g.values[0]);
    }
}

#[test]
fn a_comparison_does_not_depend_on_the_threads() {
    let one = small_comparison(1).run(&jaggies::Quiet).unwrap();
    let two = small_comparison(2).run(&jaggies::Quiet).unwrap();
    assert_eq!(one.rows, two.rows);
    assert_eq!((one.threads, two.threads), (1, 2));
}

#[test]
fn comparisons_refuse_bad_settings_and_stop_when_asked() {
    let mut bad = small_comparison(1);
    bad.sizes = vec![];
    assert!(matches!(bad.run(&jaggies::Quiet), Err(Error::InvalidArgument { name: "sizes", .. })));
    let mut bad = small_comparison(1);
    bad.threads = Some(0);
    assert!(matches!(bad.run(&jaggies::Quiet), Err(Error::InvalidArgument { name: "threads", .. })));
    let stop = StopAfter { after: 5, done: AtomicU64::new(0) };
    assert_eq!(small_comparison(2).run(&stop), Err(Error::Cancelled));
}

#[test]
fn a_pool_is_sixteen_seeds_and_its_discrepancy_their_brute_force_mean() {
    let sampling = Sampling {
        pattern: PatternSpec::Kind(Kind::Jittered),
        per_pixel: PerPixel::Pool,
        spp: 5,
        seed: 40,
        candidates: 0,
    };
    let resolved = sampling.resolve(&jaggies::Quiet).unwrap();
    let PixelPatterns::Pool { sets, seed } = &resolved.patterns else { panic!("{:?}", resolved.patterns) };
    assert_eq!((sets.len(), *seed), (POOL, 40));
    for (k, set) in sets.iter().enumerate() {
        assert_eq!(set, generate(Kind::Jittered, 5, 40 + k as u64).unwrap().points());
    }
    let mean = sets.iter().map(|s| brute_value(&SampleSet::try_from(s.as_slice()).unwrap())).sum::<f64>() / POOL as f64;
    assert!((resolved.discrepancy(&jaggies::Quiet).unwrap() - mean).abs() <= 1e-15 * mean);
}

#[test]
fn best_and_optimised_samplings_cost_their_candidates_and_given_sets_must_fit() {
    let best = Sampling { pattern: PatternSpec::Best, per_pixel: PerPixel::Same, spp: 4, seed: 1, candidates: 10 };
    assert_eq!(best.units(), 10);
    let counted = StopAfter { after: u64::MAX, done: AtomicU64::new(0) };
    let resolved = best.resolve(&counted).unwrap();
    assert_eq!(counted.done.load(Ordering::Relaxed), 10);
    let PixelPatterns::Same(points) = &resolved.patterns else { panic!() };
    // The best of 10 is no worse than the first candidate, judged by brute force.
    let chosen = brute_value(&SampleSet::try_from(points.as_slice()).unwrap());
    let first = brute_value(&generate(Kind::Jittered, 4, jaggies::search::candidate_seed(1, 0)).unwrap());
    assert!(chosen <= first, "{chosen} > {first}");
    let pool = Sampling { per_pixel: PerPixel::Pool, ..best.clone() };
    assert_eq!(pool.units(), 10 * POOL as u64);
    let given = Sampling {
        pattern: PatternSpec::Given {
            points: generate(Kind::Grid, 9, 0).unwrap().into_points(),
            name: "grid.txt".into(),
        },
        per_pixel: PerPixel::Same,
        spp: 4,
        seed: 0,
        candidates: 0,
    };
    assert!(matches!(given.resolve(&jaggies::Quiet), Err(Error::InvalidArgument { name: "spp", .. })));
    let no_budget = Sampling { candidates: 0, ..best };
    assert!(matches!(no_budget.resolve(&jaggies::Quiet), Err(Error::InvalidArgument { name: "candidates", .. })));
}

#[test]
fn in_the_demo_no_fixed_pattern_errs_on_an_edge_by_more_than_its_discrepancy() {
    let demo = Demo { width: 24, height: 16, spp: 4, candidates: 8, reference_spp: 16, seed: 3, threads: Some(2) };
    let report = demo.run(&jaggies::Quiet).unwrap();
    let mut checked = 0;
    for scene in report.scenes.iter().filter(|s| s.analytic_reference) {
        for p in scene.patterns.iter().filter(|p| ["grid", "random", "jittered", "best", "optimised"].contains(&p.slug))
        {
            // The images are f32: only that rounding may carry the error past the bound.
            assert!(
                p.errors.max <= p.discrepancy + 1e-6,
                "{} {}: {} > {}",
                scene.name,
                p.slug,
                p.errors.max,
                p.discrepancy
            );
            checked += 1;
        }
        let grid = scene.patterns.iter().find(|p| p.slug == "grid").unwrap();
        assert_eq!(grid.discrepancy, brute_value(&generate(Kind::Grid, 4, 0).unwrap()));
    }
    assert!(checked >= 10, "{checked}");
    let again = Demo { threads: Some(1), ..demo }.run(&jaggies::Quiet).unwrap();
    assert_eq!(again.files(), report.files());
}

#[test]
fn a_comparison_by_another_measure_tabulates_that_measure() {
    use jaggies::measures::{star, Measure};
    let comparison = Comparison { measure: Measure::Star, ..small_comparison(2) };
    let table = comparison.run(&jaggies::Quiet).unwrap();
    for row in table.rows.iter().filter(|r| !r.searched) {
        let kind: Kind = row.name.parse().unwrap();
        for (cell, &n) in row.cells.iter().zip(&table.settings.sizes) {
            let seeds = if kind.is_random() { 2 } else { 1 };
            // Against the star discrepancy's O(n³) brute force.
            let expected: Vec<f64> =
                (0..seeds).map(|s| star::brute(generate(kind, n, s).unwrap().points()).value).collect();
            assert_eq!(cell.values, expected, "{kind} n = {n}");
        }
    }
    let md = table.markdown("jaggies compare --measure star", "patterns-star.png");
    assert!(md.starts_with("# Sample patterns by exact star discrepancy"));
    assert!(!md.contains("theory: 1/(2√n)"), "the grid's half-plane law is not the star's");
    // A smooth measure: the searches descend its gradient, and the table says so.
    let cd = Comparison { measure: Measure::Centered, ..small_comparison(1) }.run(&jaggies::Quiet).unwrap();
    assert!(cd.markdown("c", "p.png").contains("gradient descent"));
}
