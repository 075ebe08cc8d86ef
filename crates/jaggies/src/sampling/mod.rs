//! Sample patterns: the generators a user compares against, all deterministic in `(kind, n, seed)`.
//!
//! # Design note
//!
//! *What.* [`generate`] makes `n` points in `[0, 1)²` of a [`Kind`]: regular and stratified
//! patterns (`stratified`), low-discrepancy sequences and lattices (`low_discrepancy`), and
//! Poisson-disk points (`poisson`).
//!
//! *Determinism.* Every random choice comes from [`rng::Rng`] seeded from the seed (integer
//! arithmetic only), and every coordinate is computed by IEEE operations in a fixed order, so the
//! same kind, `n` and seed give the same points bit for bit on every platform. Deterministic kinds
//! (`grid`, `hammersley`, `halton`, `sobol-unscrambled`, `fibonacci`, `r2`) ignore the seed.
//!
//! *Layouts.* Stratified kinds lay `n` out as the most square `r × c` with `r·c = n` (`r ≤ c`, `r`
//! the largest divisor of `n` not above `√n`): a prime `n` is one row.
//!
//! *References.* Chiu, Shirley and Wang, "Multi-jittered sampling", Graphics Gems IV (1994); Kensler,
//! "Correlated multi-jittered sampling", Pixar TM 13-01 (2013); Burley, "Practical hash-based Owen
//! scrambling", JCGT 9(4) (2020); Roberts, "The unreasonable effectiveness of quasirandom sequences"
//! (2018); Yuksel, "Sample elimination for generating Poisson disk sample sets", CGF 34(2) (2015).

pub(crate) mod low_discrepancy;
pub(crate) mod poisson;
pub mod rng;
pub(crate) mod stratified;

use crate::error::Error;
use crate::predicates::Point;
use crate::sample_set::SampleSet;

crate::named_enum! {
    /// The sample patterns, by the names the command line and Python use.
    pub enum Kind: "pattern" {
        /// The regular grid, centred in its cells.
        Grid = "grid",
        /// Uniform random points.
        Random = "random",
        /// One uniform point in each cell of the grid.
        Jittered = "jittered",
        /// Latin hypercube: one point in each of `n` columns and each of `n` rows.
        NRooks = "nrooks",
        /// Chiu–Shirley–Wang multi-jittered: jittered and n-rooks at once.
        MultiJitter = "multijitter",
        /// Kensler's correlated multi-jittered.
        Cmj = "cmj",
        /// `(i/n, φ₂(i))`.
        Hammersley = "hammersley",
        /// `(φ₂(i), φ₃(i))` for `i = 1..=n`.
        Halton = "halton",
        /// Halton with random digit permutations per base and digit.
        HaltonScrambled = "halton-scrambled",
        /// The 2D Sobol' (0,2)-sequence, Owen-scrambled (Burley's hash) with a shuffled index.
        Sobol = "sobol",
        /// The 2D Sobol' (0,2)-sequence in Gray-code order, as published.
        SobolUnscrambled = "sobol-unscrambled",
        /// The Fibonacci lattice (a rank-1 lattice with golden-ratio generator).
        Fibonacci = "fibonacci",
        /// Roberts' R2 Kronecker sequence.
        R2 = "r2",
        /// Poisson-disk by weighted sample elimination (toroidal distance).
        Poisson = "poisson",
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(Kind);

/// The construction behind a [`Kind`], apart from how it is randomised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sequence {
    /// The regular grid.
    Grid,
    /// Independent uniform points.
    Random,
    /// One point per cell of the grid.
    Jittered,
    /// One point per row and per column.
    NRooks,
    /// Chiu–Shirley–Wang multi-jittered.
    MultiJitter,
    /// Kensler's correlated multi-jittered.
    Cmj,
    /// The Hammersley set.
    Hammersley,
    /// The Halton sequence.
    Halton,
    /// The Sobol' (0,2)-sequence.
    Sobol,
    /// The Fibonacci lattice.
    Fibonacci,
    /// Roberts' R2 sequence.
    R2,
    /// Poisson-disk points.
    Poisson,
}

/// How a [`Kind`] randomises its [`Sequence`] beyond the sequence's own randomness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scrambling {
    /// As constructed.
    None,
    /// A random permutation of the digits, per base and digit (Halton).
    DigitPermutations,
    /// Owen scrambling by Burley's hash, with a shuffled index (Sobol').
    Owen,
}

impl Kind {
    /// The construction behind the kind.
    pub fn sequence(self) -> Sequence {
        match self {
            Kind::Grid => Sequence::Grid,
            Kind::Random => Sequence::Random,
            Kind::Jittered => Sequence::Jittered,
            Kind::NRooks => Sequence::NRooks,
            Kind::MultiJitter => Sequence::MultiJitter,
            Kind::Cmj => Sequence::Cmj,
            Kind::Hammersley => Sequence::Hammersley,
            Kind::Halton | Kind::HaltonScrambled => Sequence::Halton,
            Kind::Sobol | Kind::SobolUnscrambled => Sequence::Sobol,
            Kind::Fibonacci => Sequence::Fibonacci,
            Kind::R2 => Sequence::R2,
            Kind::Poisson => Sequence::Poisson,
        }
    }

    /// How the kind scrambles its sequence.
    pub fn scrambling(self) -> Scrambling {
        match self {
            Kind::HaltonScrambled => Scrambling::DigitPermutations,
            Kind::Sobol => Scrambling::Owen,
            _ => Scrambling::None,
        }
    }

    /// Whether the seed changes the points.
    pub fn is_random(self) -> bool {
        self.scrambling() != Scrambling::None
            || matches!(
                self.sequence(),
                Sequence::Random
                    | Sequence::Jittered
                    | Sequence::NRooks
                    | Sequence::MultiJitter
                    | Sequence::Cmj
                    | Sequence::Poisson
            )
    }
}

/// The most points a generated pattern may have (`2^24`).
pub const MAX_POINTS: usize = 1 << 24;

/// `n` points of the pattern, in `[0, 1)²`, as a sample set: the same kind, `n` and seed give the
/// same points bit for bit. Errors: [`Error::InvalidArgument`] for `n` of 0 or above
/// [`MAX_POINTS`].
///
/// ```
/// use jaggies::sampling::{generate, Kind};
///
/// let a = generate(Kind::Sobol, 64, 7).unwrap();
/// assert_eq!(a, generate(Kind::Sobol, 64, 7).unwrap());
/// assert_ne!(a, generate(Kind::Sobol, 64, 8).unwrap());
/// assert!(generate(Kind::Grid, 0, 0).is_err());
/// ```
pub fn generate(kind: Kind, n: usize, seed: u64) -> Result<SampleSet, Error> {
    let mut points = Vec::new();
    generate_into(kind, n, seed, &mut points)?;
    Ok(SampleSet::new(points).expect("generated points are a sample set"))
}

/// As [`generate`], into `out` (cleared first), for loops that generate many sets.
pub fn generate_into(kind: Kind, n: usize, seed: u64, out: &mut Vec<Point>) -> Result<(), Error> {
    check_points(n)?;
    out.clear();
    out.extend(generate_points(kind, n, seed));
    Ok(())
}

/// Checks a number of points for a pattern: at least 1, at most [`MAX_POINTS`].
pub fn check_points(n: usize) -> Result<(), Error> {
    if n == 0 {
        return Err(Error::InvalidArgument { name: "n", message: "a pattern has at least one point".into() });
    }
    if n > MAX_POINTS {
        return Err(Error::InvalidArgument { name: "n", message: format!("{n}: at most {MAX_POINTS} points") });
    }
    Ok(())
}

/// The points of a pattern, for `n` already checked.
pub(crate) fn generate_points(kind: Kind, n: usize, seed: u64) -> Vec<Point> {
    debug_assert!(check_points(n).is_ok());
    let scrambled = kind.scrambling() != Scrambling::None;
    let points = match kind.sequence() {
        Sequence::Grid => stratified::grid(n),
        Sequence::Random => stratified::random(n, seed),
        Sequence::Jittered => stratified::jittered(n, seed),
        Sequence::NRooks => stratified::nrooks(n, seed),
        Sequence::MultiJitter => stratified::multijitter(n, seed),
        Sequence::Cmj => stratified::cmj(n, seed),
        Sequence::Hammersley => low_discrepancy::hammersley(n),
        Sequence::Halton => low_discrepancy::halton(n, scrambled.then_some(seed)),
        Sequence::Sobol => low_discrepancy::sobol(n, scrambled.then_some(seed)),
        Sequence::Fibonacci => low_discrepancy::fibonacci(n),
        Sequence::R2 => low_discrepancy::r2(n),
        Sequence::Poisson => poisson::poisson_disk(n, seed),
    };
    debug_assert_eq!(points.len(), n);
    debug_assert!(points.iter().all(|p| (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y)));
    points
}

/// The most square layout `(rows, columns)` of `n` cells: `rows` is the largest divisor of `n` with
/// `rows² ≤ n`.
pub fn layout(n: usize) -> (usize, usize) {
    let mut rows = (n as f64).sqrt() as usize;
    while rows * rows > n {
        rows -= 1;
    }
    while (rows + 1) * (rows + 1) <= n {
        rows += 1;
    }
    while n % rows != 0 {
        rows -= 1;
    }
    (rows, n / rows)
}

/// Keeps a coordinate in `[0, 1)`: `(k + u)/m` with `u < 1` can round up to exactly 1.
#[inline]
pub(crate) fn below_one(x: f64) -> f64 {
    if x < 1.0 {
        x
    } else {
        1.0f64.next_down()
    }
}
