//! Sample patterns: the generators a user compares against, all deterministic in `(kind, n, seed)`.
//!
//! # Design note
//!
//! *What.* [`generate`] makes `n` points in `[0, 1)²` of a [`Kind`]: regular and stratified
//! patterns ([`stratified`]), low-discrepancy sequences and lattices ([`low_discrepancy`]), and
//! Poisson-disk points ([`poisson`]).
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

pub mod low_discrepancy;
pub mod poisson;
pub mod rng;
pub mod stratified;

use crate::predicates::Point;
use std::fmt;
use std::str::FromStr;

/// The sample patterns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// The regular grid, centred in its cells.
    Grid,
    /// Uniform random points.
    Random,
    /// One uniform point in each cell of the grid.
    Jittered,
    /// Latin hypercube: one point in each of `n` columns and each of `n` rows.
    NRooks,
    /// Chiu–Shirley–Wang multi-jittered: jittered and n-rooks at once.
    MultiJitter,
    /// Kensler's correlated multi-jittered.
    Cmj,
    /// `(i/n, φ₂(i))`.
    Hammersley,
    /// `(φ₂(i), φ₃(i))` for `i = 1..=n`.
    Halton,
    /// Halton with random digit permutations per base and digit.
    HaltonScrambled,
    /// The 2D Sobol' (0,2)-sequence, Owen-scrambled (Burley's hash) with a shuffled index.
    Sobol,
    /// The 2D Sobol' (0,2)-sequence in Gray-code order, as published.
    SobolUnscrambled,
    /// The Fibonacci lattice (a rank-1 lattice with golden-ratio generator).
    Fibonacci,
    /// Roberts' R2 Kronecker sequence.
    R2,
    /// Poisson-disk by weighted sample elimination (toroidal distance).
    Poisson,
}

impl Kind {
    pub const ALL: [Kind; 14] = [
        Kind::Grid,
        Kind::Random,
        Kind::Jittered,
        Kind::NRooks,
        Kind::MultiJitter,
        Kind::Cmj,
        Kind::Hammersley,
        Kind::Halton,
        Kind::HaltonScrambled,
        Kind::Sobol,
        Kind::SobolUnscrambled,
        Kind::Fibonacci,
        Kind::R2,
        Kind::Poisson,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Grid => "grid",
            Kind::Random => "random",
            Kind::Jittered => "jittered",
            Kind::NRooks => "nrooks",
            Kind::MultiJitter => "multijitter",
            Kind::Cmj => "cmj",
            Kind::Hammersley => "hammersley",
            Kind::Halton => "halton",
            Kind::HaltonScrambled => "halton-scrambled",
            Kind::Sobol => "sobol",
            Kind::SobolUnscrambled => "sobol-unscrambled",
            Kind::Fibonacci => "fibonacci",
            Kind::R2 => "r2",
            Kind::Poisson => "poisson",
        }
    }

    /// Whether the seed changes the points.
    pub fn is_random(self) -> bool {
        !matches!(
            self,
            Kind::Grid | Kind::Hammersley | Kind::Halton | Kind::SobolUnscrambled | Kind::Fibonacci | Kind::R2
        )
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Kind {
    type Err = String;
    fn from_str(s: &str) -> Result<Kind, String> {
        Kind::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
            format!("unknown pattern '{s}' (expected one of: {})", names.join(", "))
        })
    }
}

/// `n ≥ 1` points of the pattern, in `[0, 1)²`.
pub fn generate(kind: Kind, n: usize, seed: u64) -> Vec<Point> {
    assert!(n >= 1, "a pattern has at least one point");
    let points = match kind {
        Kind::Grid => stratified::grid(n),
        Kind::Random => stratified::random(n, seed),
        Kind::Jittered => stratified::jittered(n, seed),
        Kind::NRooks => stratified::nrooks(n, seed),
        Kind::MultiJitter => stratified::multijitter(n, seed),
        Kind::Cmj => stratified::cmj(n, seed),
        Kind::Hammersley => low_discrepancy::hammersley(n),
        Kind::Halton => low_discrepancy::halton(n, None),
        Kind::HaltonScrambled => low_discrepancy::halton(n, Some(seed)),
        Kind::Sobol => low_discrepancy::sobol(n, Some(seed)),
        Kind::SobolUnscrambled => low_discrepancy::sobol(n, None),
        Kind::Fibonacci => low_discrepancy::fibonacci(n),
        Kind::R2 => low_discrepancy::r2(n),
        Kind::Poisson => poisson::poisson_disk(n, seed),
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
