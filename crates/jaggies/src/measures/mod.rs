//! Measures of a sample set: the half-plane discrepancy and the others users compare it with.
//!
//! # Design note
//!
//! *What.* One [`Measure`] names each (`docs/measures.md` defines them exactly):
//! - `halfplane`: the exact half-plane discrepancy, the worst pixel error on a straight edge
//!   ([`crate::discrepancy`](mod@crate::discrepancy));
//! - `random-edge`: `D_RE`, the RMS pixel error over random straight edges, by its closed form
//!   ([`random_edge`]), smooth, with a gradient;
//! - `star`: the exact L∞ star discrepancy with a witness box ([`star`]);
//! - `l2-star`, `cd`, `wd`, `md`: the L2 discrepancies exactly as `scipy.stats.qmc.discrepancy`
//!   returns them, `cd`, `wd` and `md` squared as scipy returns them ([`Measure::squared`]);
//!   smooth, with gradients.
//!
//! The power spectrum is not one number: it is [`spectrum`].
//!
//! *How they are called.* [`measure`] computes any of them for a [`SampleSet`] and returns a
//! [`Measured`]: the half-plane and star results carry their witness and exact value, the smooth
//! ones their value. [`gradient`] gives a smooth measure's value and gradient with respect to every
//! point, for optimisers. Every front end (the command line's `--measure`, Python's
//! `discrepancy(method=...)`) goes through these two.
//!
//! *Exactness.* `halfplane` and `star` are exact, correctly rounded; the smooth measures are
//! floating point with compensated sums (a few `1e-16` absolute). All are deterministic: the same
//! bits whatever the number of threads.
//!
//! *Complexity.* `halfplane` `O(n² log n)`; `star` `O(n²)`; the smooth ones `O(n²)`, four pairs per
//! instruction and parallel; their gradients `O(n²)`.

pub(crate) mod l2;
pub(crate) mod pairs;
pub mod random_edge;
pub mod spectrum;
pub mod star;

use crate::discrepancy::{discrepancy_with, Discrepancy, Options};
use crate::error::Error;
use crate::progress::{Cancelled, Progress};
use crate::sample_set::SampleSet;
pub use star::{StarDiscrepancy, StarWitness};

impl Default for Measure {
    /// The half-plane discrepancy, the project's measure.
    fn default() -> Measure {
        Measure::HalfPlane
    }
}

crate::named_enum! {
    /// The measures, by the names the command line and Python use.
    pub enum Measure: "measure" {
        /// The exact half-plane discrepancy (the worst error on a straight edge).
        HalfPlane = "halfplane",
        /// The random-edge discrepancy `D_RE` (the RMS error over random straight edges).
        RandomEdge = "random-edge",
        /// The exact L∞ star discrepancy (anchored boxes).
        Star = "star",
        /// scipy's `L2-star` (Warnock's formula), not squared.
        L2Star = "l2-star",
        /// scipy's `CD`, the centred L2 discrepancy, squared.
        Centered = "cd",
        /// scipy's `WD`, the wrap-around L2 discrepancy, squared.
        WrapAround = "wd",
        /// scipy's `MD`, the mixture L2 discrepancy, squared.
        Mixture = "md",
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(Measure);

impl Measure {
    /// Whether the measure is smooth in the points and has a [`gradient`].
    pub fn is_smooth(self) -> bool {
        !matches!(self, Measure::HalfPlane | Measure::Star)
    }

    /// Whether the value is exact (correctly rounded, with a witness) rather than floating point.
    pub fn is_exact(self) -> bool {
        !self.is_smooth()
    }

    /// Whether the value is a square, as scipy returns `cd`, `wd` and `md`.
    pub fn squared(self) -> bool {
        self.family().is_some_and(l2::squared_as_scipy)
    }

    /// The units of work [`measure`] reports for `set`: its points, or for `star` its distinct
    /// `x` coordinates and 1.
    pub fn progress_units(self, set: &SampleSet) -> u64 {
        match self {
            Measure::Star => star::x_candidates(set.points()) as u64,
            _ => set.len() as u64,
        }
    }

    /// The scipy `method` name of the L2 family (`"CD"`, ...), if it is one.
    pub fn scipy_name(self) -> Option<&'static str> {
        Some(match self {
            Measure::L2Star => "L2-star",
            Measure::Centered => "CD",
            Measure::WrapAround => "WD",
            Measure::Mixture => "MD",
            _ => return None,
        })
    }

    fn family(self) -> Option<l2::Family> {
        Some(match self {
            Measure::L2Star => l2::Family::L2Star,
            Measure::Centered => l2::Family::Centered,
            Measure::WrapAround => l2::Family::WrapAround,
            Measure::Mixture => l2::Family::Mixture,
            _ => return None,
        })
    }
}

/// A measure's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measured {
    /// The half-plane discrepancy, with its witness half-plane.
    HalfPlane(Discrepancy),
    /// The star discrepancy, with its witness box.
    Star(StarDiscrepancy),
    /// A smooth measure's value.
    Smooth {
        /// Which measure.
        measure: Measure,
        /// Its value (squared for `cd`, `wd`, `md`, as scipy's).
        value: f64,
        /// The number of points.
        n: u32,
    },
}

impl Measured {
    /// The value.
    pub fn value(&self) -> f64 {
        match self {
            Measured::HalfPlane(d) => d.value,
            Measured::Star(s) => s.value,
            Measured::Smooth { value, .. } => *value,
        }
    }

    /// The number of points, with multiplicity.
    pub fn n(&self) -> u32 {
        match self {
            Measured::HalfPlane(d) => d.n,
            Measured::Star(s) => s.n,
            Measured::Smooth { n, .. } => *n,
        }
    }

    /// The measure.
    pub fn measure(&self) -> Measure {
        match self {
            Measured::HalfPlane(_) => Measure::HalfPlane,
            Measured::Star(_) => Measure::Star,
            Measured::Smooth { measure, .. } => *measure,
        }
    }
}

/// The coordinates as two arrays, the layout the pair loops read.
fn columns(set: &SampleSet) -> (Vec<f64>, Vec<f64>) {
    set.points().iter().map(|p| (p.x, p.y)).unzip()
}

/// `measure` of `set`. `options` chooses the half-plane algorithm and, for every measure, the
/// threads (`None`: the current pool); `progress` hears units of work (the points, or the star's
/// `x` candidates) and may cancel.
///
/// ```
/// use jaggies::measures::{measure, Measure};
/// use jaggies::{discrepancy::Options, progress::Quiet, sampling::{generate, Kind}};
///
/// let set = generate(Kind::Grid, 16, 0).unwrap();
/// let star = measure(&set, Measure::Star, &Options::default(), &Quiet).unwrap();
/// // The 4 × 4 grid's worst box is the closed [0, 7/8]²: all 16 points in an area of 49/64.
/// assert_eq!(star.value(), 1.0 - 49.0 / 64.0);
/// ```
pub fn measure(
    set: &SampleSet,
    measure: Measure,
    options: &Options,
    progress: &dyn Progress,
) -> Result<Measured, Error> {
    if measure == Measure::HalfPlane {
        return Ok(Measured::HalfPlane(discrepancy_with(set, options, progress)?));
    }
    Ok(crate::parallel::with_threads(options.threads, || of_points(set.points(), measure, progress))??)
}

/// `measure` of points known to be a valid sample set, in this thread's pool: every measure but
/// the half-plane one (whose algorithms and options are [`discrepancy_with`]'s) goes through here.
fn of_points(
    points: &[crate::predicates::Point],
    measure: Measure,
    progress: &dyn Progress,
) -> Result<Measured, Cancelled> {
    let n = points.len() as u32;
    let columns = || -> (Vec<f64>, Vec<f64>) { points.iter().map(|p| (p.x, p.y)).unzip() };
    Ok(match measure {
        Measure::HalfPlane => Measured::HalfPlane(crate::discrepancy::Evaluator::new().evaluate_valid(points)),
        Measure::Star => Measured::Star(star::star(points, progress)?),
        Measure::RandomEdge => {
            let (xs, ys) = columns();
            Measured::Smooth { measure, value: random_edge::squared(&xs, &ys, progress)?.max(0.0).sqrt(), n }
        }
        m => {
            let (xs, ys) = columns();
            let family = m.family().expect("the rest are the L2 family");
            Measured::Smooth { measure, value: l2::value(family, &xs, &ys, progress)?, n }
        }
    })
}

/// [`of_points`] without progress: the inner loop of searches.
pub(crate) fn of_valid_points(points: &[crate::predicates::Point], measure: Measure) -> Measured {
    of_points(points, measure, &crate::progress::Quiet).expect("Quiet never cancels")
}

/// A smooth measure's value and gradient from coordinate columns (the optimiser's layout). The
/// gradient's own progress is not reported (the optimiser counts evaluations), only cancellation.
pub(crate) fn gradient_of_columns(
    xs: &[f64],
    ys: &[f64],
    measure: Measure,
    progress: &dyn Progress,
) -> Result<(f64, Vec<[f64; 2]>), Error> {
    let cancel_only = |_units: u64| progress.advance(0);
    Ok(match measure {
        Measure::RandomEdge => random_edge::with_gradient(xs, ys, &cancel_only)?,
        m => match m.family() {
            Some(family) => l2::with_gradient(family, xs, ys, &cancel_only)?,
            None => {
                return Err(Error::InvalidArgument {
                    name: "measure",
                    message: format!("{m} has no gradient (it is piecewise constant in the points)"),
                })
            }
        },
    })
}

/// A smooth measure's value and its gradient with respect to every point (`[∂/∂x, ∂/∂y]` per
/// point, in the set's order); [`Error::InvalidArgument`] for `halfplane` and `star`.
///
/// ```
/// use jaggies::measures::{gradient, Measure};
/// use jaggies::{progress::Quiet, SampleSet};
///
/// let set = SampleSet::try_from(&[[0.3, 0.4], [0.7, 0.6]][..]).unwrap();
/// let (value, g) = gradient(&set, Measure::RandomEdge, &Quiet).unwrap();
/// assert!(value > 0.0 && g.len() == 2);
/// ```
pub fn gradient(set: &SampleSet, measure: Measure, progress: &dyn Progress) -> Result<(f64, Vec<[f64; 2]>), Error> {
    let (xs, ys) = columns(set);
    gradient_of_columns(&xs, &ys, measure, progress)
}
