//! Which samples each pixel of a render uses: a pattern (a generator, the best of K, an optimised
//! set, or a given set) and a per-pixel mode (the same set everywhere, a pool of sets, or a set
//! re-randomised per pixel), resolved into the render crate's [`PixelPatterns`].

use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::search::{BestOf, Optimize};
use jaggies::{Error, Point, SampleSet};
use jaggies_render::render::PixelPatterns;

/// Which samples: a generator, the best of K jittered sets, an optimised set, or a given set.
#[derive(Clone, Debug, PartialEq)]
pub enum PatternSpec {
    /// A generator, drawn with the seed.
    Kind(Kind),
    /// The best of `candidates` jittered sets.
    Best,
    /// A jittered set optimised with `candidates` exact evaluations.
    Optimised,
    /// The atlas's best known half-plane set of `spp` points (its pool, per pixel).
    Atlas,
    /// A given set (a file's points), with the name it is shown by.
    Given {
        /// The set.
        points: Vec<Point>,
        /// What to call it (the file's name).
        name: String,
    },
}

jaggies::named_enum! {
    /// How each pixel's samples are chosen.
    pub enum PerPixel: "per-pixel mode" {
        /// The same set in every pixel (which shows the pattern's structured error).
        Same = "same",
        /// A pool of sets, assigned by a hash of the pixel.
        Pool = "pool",
        /// Re-randomised per pixel: a fresh set of a generator, or a symmetry of a fixed set.
        Scramble = "scramble",
    }
}

jaggies::serde_by_name!(PerPixel);

/// Sets in a pool.
pub const POOL: usize = 16;

/// A resolved pattern: the per-pixel samples, what to call them, and the sets whose exact
/// discrepancy describes them (one set, a pool, or 64 pixels' sets when re-randomised).
#[derive(Clone, Debug)]
pub struct Resolved {
    /// Which samples each pixel uses.
    pub patterns: PixelPatterns,
    /// A label for reports: `best of 2048 jittered, pool per pixel`.
    pub label: String,
    sets: Vec<Vec<Point>>,
}

impl Resolved {
    /// The mean exact discrepancy of the sets, reporting one unit per set (computed only when asked:
    /// for thousands of samples per pixel it takes longer than the rays).
    pub fn discrepancy(&self, progress: &dyn Progress) -> Result<f64, Error> {
        let mut total = 0.0;
        for set in &self.sets {
            total += jaggies::discrepancy(&SampleSet::try_from(set.as_slice())?).value;
            if !progress.advance(1) {
                return Err(Error::Cancelled);
            }
        }
        Ok(total / self.sets.len() as f64)
    }

    /// How many sets [`Resolved::discrepancy`] evaluates.
    pub fn sets_to_evaluate(&self) -> usize {
        self.sets.len()
    }
}

/// The fixed set of a spec for seed `seed`.
fn fixed_set(
    spec: &PatternSpec,
    spp: usize,
    seed: u64,
    candidates: usize,
    progress: &dyn Progress,
) -> Result<Vec<Point>, Error> {
    match spec {
        PatternSpec::Best => {
            Ok(BestOf { kind: Kind::Jittered, n: spp, candidates, seed, threads: None, measure: Default::default() }
                .run(progress)?
                .points)
        }
        PatternSpec::Optimised => {
            let start = generate(Kind::Jittered, spp, seed)?;
            Ok(Optimize {
                evaluations: candidates,
                seed,
                threads: None,
                measure: Default::default(),
                symmetry: jaggies::search::Symmetry::None,
                refinement: 0,
            }
            .run(&start, progress)?
            .points)
        }
        PatternSpec::Given { points, name } => {
            if points.len() != spp {
                return Err(Error::InvalidArgument {
                    name: "spp",
                    message: format!("{name} holds {} points, but spp is {spp}", points.len()),
                });
            }
            Ok(points.clone())
        }
        PatternSpec::Kind(kind) => Ok(generate(*kind, spp, seed)?.into_points()),
        PatternSpec::Atlas => atlas_entry(spp),
    }
}

/// What a render samples with: a pattern, how pixels use it, the samples per pixel, and the seed
/// and budget of any search.
///
/// ```
/// use jaggies::sampling::Kind;
/// use jaggies_studies::patterns::{Sampling, PatternSpec, PerPixel};
///
/// let sampling = Sampling { pattern: PatternSpec::Kind(Kind::Jittered), per_pixel: PerPixel::Pool, spp: 4, seed: 0, candidates: 0 };
/// let resolved = sampling.resolve(&jaggies::Quiet).unwrap();
/// assert_eq!(resolved.label, "jittered, pool per pixel");
/// assert_eq!(resolved.sets_to_evaluate(), 16);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Sampling {
    /// Which samples.
    pub pattern: PatternSpec,
    /// How each pixel's samples are chosen.
    pub per_pixel: PerPixel,
    /// Samples per pixel.
    pub spp: usize,
    /// Seed of the generator and of any search.
    pub seed: u64,
    /// Exact evaluations for a best or optimised set (each set of a pool costs as many).
    pub candidates: usize,
}

impl Sampling {
    /// The exact evaluations [`Sampling::resolve`] spends (and reports).
    pub fn units(&self) -> u64 {
        let per_set = match self.pattern {
            PatternSpec::Best | PatternSpec::Optimised => self.candidates as u64,
            _ => 0,
        };
        per_set * if self.per_pixel == PerPixel::Pool { POOL as u64 } else { 1 }
    }

    /// Resolves the pattern and the per-pixel mode into samples. Best and optimised sets cost
    /// `candidates` exact evaluations each (a pool of them, [`POOL`] times that), reported to
    /// `progress`.
    pub fn resolve(&self, progress: &dyn Progress) -> Result<Resolved, Error> {
        let Sampling { pattern: spec, per_pixel: mode, spp, seed, candidates } = self;
        let (mode, spp, seed, candidates) = (*mode, *spp, *seed, *candidates);
        if matches!(spec, PatternSpec::Best | PatternSpec::Optimised) && candidates == 0 {
            return Err(Error::InvalidArgument {
                name: "candidates",
                message: "best and optimised patterns need at least one exact evaluation".into(),
            });
        }
        let name = match spec {
            PatternSpec::Kind(k) => k.name().to_string(),
            PatternSpec::Best => format!("best of {candidates} jittered"),
            PatternSpec::Optimised => format!("optimised ({candidates} evaluations)"),
            PatternSpec::Atlas => format!("atlas (n = {spp})"),
            PatternSpec::Given { name, .. } => name.clone(),
        };
        let (patterns, sets, suffix) = match mode {
            PerPixel::Same => {
                let set = fixed_set(spec, spp, seed, candidates, progress)?;
                (PixelPatterns::Same(set.clone()), vec![set], "")
            }
            PerPixel::Pool => {
                if matches!(spec, PatternSpec::Given { .. }) {
                    return Err(Error::InvalidArgument {
                        name: "per-pixel",
                        message: "pool needs a generator, best or optimised: one given set is one set".into(),
                    });
                }
                let sets: Vec<Vec<Point>> = if *spec == PatternSpec::Atlas {
                    atlas_pool(spp)?
                } else {
                    (0..POOL as u64)
                        .map(|k| fixed_set(spec, spp, seed.wrapping_add(k), candidates, progress))
                        .collect::<Result<_, _>>()?
                };
                (PixelPatterns::Pool { sets: sets.clone(), seed }, sets, ", pool per pixel")
            }
            PerPixel::Scramble => match spec {
                PatternSpec::Kind(kind) => {
                    jaggies::sampling::check_points(spp)?;
                    let p = PixelPatterns::Regenerate { kind: *kind, n: spp, seed };
                    // The discrepancy varies per pixel: 64 pixels' sets describe it.
                    let sets = (0..64)
                        .map(|k| {
                            let mut sample = Vec::new();
                            p.samples(k * 7 % 61, k * 13 % 59, &mut sample);
                            sample
                        })
                        .collect();
                    (p, sets, ", re-randomised per pixel")
                }
                _ => {
                    let set = fixed_set(spec, spp, seed, candidates, progress)?;
                    (PixelPatterns::Symmetries { set: set.clone(), seed }, vec![set], ", a symmetry per pixel")
                }
            },
        };
        Ok(Resolved { patterns, label: format!("{name}{suffix}"), sets })
    }
}

/// The embedded atlas entry of `n` points.
fn atlas_entry(n: usize) -> Result<Vec<Point>, Error> {
    let entry = crate::atlas::embedded(jaggies::Measure::HalfPlane, n).ok_or_else(|| Error::InvalidArgument {
        name: "spp",
        message: format!(
            "the atlas has no entry for {n} samples per pixel (it has {})",
            crate::atlas::describe_sizes(&crate::atlas::embedded_sizes(jaggies::Measure::HalfPlane))
        ),
    })?;
    let entry = entry.map_err(|e| Error::InvalidArgument { name: "atlas", message: e.to_string() })?;
    Ok(entry.points)
}

/// The embedded pool of `n` points.
fn atlas_pool(n: usize) -> Result<Vec<Vec<Point>>, Error> {
    let pool = crate::atlas::embedded_pool(jaggies::Measure::HalfPlane, n).ok_or_else(|| Error::InvalidArgument {
        name: "spp",
        message: format!(
            "the atlas has no pool for {n} samples per pixel (it has pools of {})",
            crate::atlas::describe_sizes(&crate::atlas::embedded_pool_sizes(jaggies::Measure::HalfPlane))
        ),
    })?;
    let pool = pool.map_err(|message| Error::InvalidArgument { name: "atlas", message })?;
    Ok(pool.members.iter().map(|m| m.points.iter().map(|&[x, y]| Point::new(x, y)).collect()).collect())
}
