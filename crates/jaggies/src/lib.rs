//! Jaggies: the exact half-plane discrepancy of supersampling patterns, and the tools around it.
//!
//! The pixel is the unit square `[0,1]²`; a sample set is a non-empty multiset of points in it
//! ([`SampleSet`]). [`discrepancy()`] computes its half-plane discrepancy, the largest gap over
//! every straight edge between the area an edge's half-plane covers and the fraction of samples it
//! holds, *exactly*: the value is the exact value correctly rounded, with a [`Witness`] half-plane
//! that attains it, the same from every algorithm, bit for bit.
//!
//! ```
//! use jaggies::{discrepancy, sampling::{generate, Kind}};
//!
//! let set = generate(Kind::Hammersley, 16, 0).unwrap();
//! let d = discrepancy(&set);
//! assert_eq!(d.exact().to_string(), "95/512");
//! assert_eq!(d.value, 0.185546875);
//! ```
//!
//! The parts:
//! - [`predicates`]: every combinatorial decision, exact for all finite doubles; [`construct`]:
//!   floating-point constructions with proven error bounds; [`exact`]: exact values and their
//!   correct rounding.
//! - [`discrepancy`](mod@discrepancy): the definition, the algorithms ([`Algorithm`]), the result
//!   ([`Discrepancy`]) and the [`Evaluator`] for loops over many sets; [`arrangement`] and [`dual`]:
//!   the dual line arrangement in a DCEL.
//! - [`measures`]: the other measures (random-edge, star, scipy's L2 family) and the power
//!   [`measures::spectrum`], behind one [`Measure`].
//! - [`sampling`]: the pattern generators; [`search`]: best-of-K and the optimiser; [`atlas`]: the
//!   best known sets as checked data.
//! - [`text`]: the sample-set text format; [`progress`], [`Error`], [`memory`]: what long work
//!   reports, how it fails, what it may use.
//!
//! Features: `serde` derives serialisation for the results (the keys every front end prints);
//! `internals` exposes building blocks for the project's own tests and benchmarks (not a stable API).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod arrangement;
pub mod atlas;
pub mod construct;
pub mod discrepancy;
pub mod dual;
pub mod error;
pub mod exact;
pub mod measures;
pub mod memory;
pub mod names;
pub mod parallel;
pub mod predicates;
pub mod progress;
pub mod sample_set;
pub mod sampling;
pub mod search;
#[cfg(feature = "serde")]
mod serialise;
pub mod text;

pub use discrepancy::{discrepancy, discrepancy_with, Algorithm, Discrepancy, Evaluator, Options, Through, Witness};
pub use error::Error;
pub use exact::ExactValue;
pub use measures::{measure, Measure, Measured};
pub use predicates::{Point, Sign};
pub use progress::{Cancelled, Progress, Quiet};
pub use sample_set::{SampleSet, SampleSetError};

/// Building blocks the project's tests and benchmarks exercise directly: not a stable API.
#[cfg(feature = "internals")]
pub mod internals {
    use crate::arrangement::Arrangement;
    pub use crate::construct::fast::{
        area_left_of_chord, areas_left_of_lines_through_interior, direction_is_regular, Edge,
        SMALLEST_REGULAR_COMPONENT,
    };
    pub use crate::predicates::internal::{
        biased_pencil_key, cmp_pencil_keys, cmp_pencil_keys_x8, lex_key, orient2d_exact, pencil_key,
        pencil_key_of_folded,
    };
    use crate::predicates::Point;

    /// The distinct points of `points` in lexicographic order, with their multiplicities: the form
    /// every algorithm works on.
    pub fn distinct(points: &[Point]) -> (Vec<Point>, Vec<u32>) {
        let d = crate::sample_set::Distinct::new(points);
        (d.points, d.weights)
    }

    pub use crate::search::ChainEvaluation;

    /// The best value of one annealing chain of `budget` evaluations from `start`, in the space of
    /// the symmetry `auto` gives its first chain, with the quick evaluation or one of the
    /// incremental ones: all make the same decisions, and the benchmark compares their times.
    pub fn quick_chain(start: &[Point], budget: usize, seed: u64, evaluation: ChainEvaluation) -> f64 {
        crate::search::quick_chain(start, budget, seed, evaluation)
    }

    /// An empty arrangement, for tests that insert lines one at a time ([`insert_line`]).
    pub fn empty_arrangement() -> Arrangement {
        Arrangement::with_capacity(0, 0, 0, 0)
    }

    /// Inserts the dual line of `p` (not yet inserted) with multiplicity `weight`, by walking its
    /// zone; the number of half-edges visited. Any order of insertion gives the same subdivision.
    pub fn insert_line(arrangement: &mut Arrangement, p: Point, weight: u32) -> u32 {
        arrangement.insert(p, weight)
    }
}

/// The README's Rust examples, compiled and run as doctests so that they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
