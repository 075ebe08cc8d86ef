//! The power spectrum of a sample set: its periodogram on the integer frequencies up to a radius,
//! the radial average and the anisotropy, averaged over realisations for random patterns.
//!
//! # Design note
//!
//! *What.* `P(k) = |Σ_j exp(−2πi k·p_j)|² / n` for `k ∈ ℤ²` with `|k_x|, |k_y| ≤ R`
//! (`docs/measures.md`). The radial average at `ρ` is the mean of `P` over the ring
//! `ρ ≤ |k| < ρ + 1` (rings `0 ≤ ρ < R`, which lie inside the grid; `k = 0`, where `P = n`, is left
//! out); the anisotropy is the variance over the ring divided by the squared mean (0 for a
//! perfectly isotropic spectrum; about 1 for a single white-noise realisation). Lagae and Dutré's
//! and UTK's diagnostics.
//!
//! *How.* For each point the factors `exp(−2πi k_x x)` and `exp(−2πi k_y y)` are computed once
//! (`sin_cos`, `2(2R + 1)` per point), and every frequency's sum is their product accumulated over
//! the points: `O(n·R²)`, rows of `k_y` in parallel, each row summed in point order, so the same
//! bits whatever the threads. Realisations are averaged frequency by frequency, then the rings
//! are taken of the average.
//!
//! *Limits.* The grid has `(2R + 1)²` frequencies; [`MAX_FREQUENCIES`] bounds it (a radius too
//! large for memory is refused with [`Error::InvalidArgument`] named `radius`).

use crate::error::Error;
use crate::predicates::Point;
use crate::progress::Progress;
use rayon::prelude::*;

/// The most frequencies a spectrum holds: `(2R + 1)² ≤ 2^26` (512 MiB of doubles), so `R ≤ 4095`.
pub const MAX_FREQUENCIES: usize = 1 << 26;

/// A periodogram with its radial statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The largest `|k_x|` and `|k_y|`.
    pub radius: usize,
    /// Points per realisation.
    pub n: usize,
    /// Realisations averaged.
    pub realisations: usize,
    /// `P(k)` for `k_y` from `−R` to `R` (rows), `k_x` from `−R` to `R` (columns).
    pub power: Vec<f64>,
    /// The radial average over `ρ ≤ |k| < ρ + 1`, for `ρ = 0..R` (`k = 0` excluded).
    pub radial: Vec<f64>,
    /// Variance over each ring divided by its squared mean.
    pub anisotropy: Vec<f64>,
}

impl Spectrum {
    /// `P(k_x, k_y)`.
    pub fn at(&self, kx: i64, ky: i64) -> f64 {
        let (r, side) = (self.radius as i64, 2 * self.radius as i64 + 1);
        self.power[((ky + r) * side + (kx + r)) as usize]
    }
}

/// Checks a radius against [`MAX_FREQUENCIES`].
pub fn check_radius(radius: usize) -> Result<(), Error> {
    let side = radius.checked_mul(2).and_then(|d| d.checked_add(1));
    match side.and_then(|s| s.checked_mul(s)) {
        Some(f) if radius >= 1 && f <= MAX_FREQUENCIES => Ok(()),
        _ if radius == 0 => Err(Error::InvalidArgument { name: "radius", message: "must be at least 1".into() }),
        _ => Err(Error::InvalidArgument {
            name: "radius",
            message: format!(
                "{radius} needs (2·{radius} + 1)² frequencies, more than the {MAX_FREQUENCIES} that fit in memory: at most {}",
                max_radius()
            ),
        }),
    }
}

/// The largest radius [`check_radius`] accepts.
pub fn max_radius() -> usize {
    (((MAX_FREQUENCIES as f64).sqrt() as usize) - 1) / 2
}

/// The periodogram of one set (no rings yet).
fn periodogram(points: &[Point], radius: usize) -> Vec<f64> {
    let side = 2 * radius + 1;
    let r = radius as i64;
    // exp(−2πi k t) for k = −R..=R, per point and axis.
    let factors = |t: f64| -> Vec<(f64, f64)> {
        (-r..=r)
            .map(|k| {
                // The phase reduced exactly enough: k·t mod 1 before the multiplication by 2π.
                let phase = (k as f64 * t).rem_euclid(1.0);
                let (s, c) = (-std::f64::consts::TAU * phase).sin_cos();
                (c, s)
            })
            .collect()
    };
    let xf: Vec<Vec<(f64, f64)>> = points.iter().map(|p| factors(p.x)).collect();
    let yf: Vec<Vec<(f64, f64)>> = points.iter().map(|p| factors(p.y)).collect();
    let n = points.len() as f64;
    (0..side)
        .into_par_iter()
        .flat_map_iter(|row| {
            let mut re = vec![0.0; side];
            let mut im = vec![0.0; side];
            for (x, y) in xf.iter().zip(&yf) {
                let (yc, ys) = y[row];
                for (col, &(xc, xs)) in x.iter().enumerate() {
                    re[col] += xc * yc - xs * ys;
                    im[col] += xc * ys + xs * yc;
                }
            }
            re.into_iter().zip(im).map(move |(a, b)| (a * a + b * b) / n)
        })
        .collect()
}

/// The spectrum of `sets` (one realisation each, all of the same size), averaged; one progress
/// unit per set.
pub fn spectrum(sets: &[Vec<Point>], radius: usize, progress: &dyn Progress) -> Result<Spectrum, Error> {
    check_radius(radius)?;
    let first = sets.first().ok_or(Error::InvalidArgument { name: "realisations", message: "at least one".into() })?;
    let n = first.len();
    if n == 0 || sets.iter().any(|s| s.len() != n) {
        return Err(Error::InvalidArgument {
            name: "realisations",
            message: "every set needs the same, non-zero size".into(),
        });
    }
    let side = 2 * radius + 1;
    let mut power = vec![0.0; side * side];
    for set in sets {
        for (total, p) in power.iter_mut().zip(periodogram(set, radius)) {
            *total += p;
        }
        if !progress.advance(1) {
            return Err(Error::Cancelled);
        }
    }
    for p in &mut power {
        *p /= sets.len() as f64;
    }
    let (radial, anisotropy) = rings(&power, radius);
    Ok(Spectrum { radius, n, realisations: sets.len(), power, radial, anisotropy })
}

/// The default radius for `n` points: `4⌈√n⌉`, at least 16 (blue noise's peak is near `√n`).
pub fn default_radius(n: usize) -> usize {
    (4 * (n as f64).sqrt().ceil() as usize).max(16)
}

/// The spectrum of `realisations` sets of `kind` with `n` points, realisation `r` drawn with
/// [`crate::search::candidate_seed`]`(seed, r)`, averaged; one progress unit per realisation.
pub fn of_kind(
    kind: crate::sampling::Kind,
    n: usize,
    realisations: usize,
    seed: u64,
    radius: usize,
    progress: &dyn Progress,
) -> Result<Spectrum, Error> {
    check_radius(radius)?;
    crate::sampling::check_points(n)?;
    if realisations == 0 {
        return Err(Error::InvalidArgument { name: "realisations", message: "at least one realisation".into() });
    }
    let sets: Vec<Vec<Point>> = (0..realisations)
        .map(|r| crate::sampling::generate(kind, n, crate::search::candidate_seed(seed, r)).map(|s| s.into_points()))
        .collect::<Result<_, _>>()?;
    spectrum(&sets, radius, progress)
}

/// The mean and the anisotropy of every ring `ρ ≤ |k| < ρ + 1`, `ρ < R`.
fn rings(power: &[f64], radius: usize) -> (Vec<f64>, Vec<f64>) {
    let r = radius as i64;
    let side = 2 * radius + 1;
    let mut sums = vec![(0.0f64, 0.0f64, 0usize); radius];
    for ky in -r..=r {
        for kx in -r..=r {
            if kx == 0 && ky == 0 {
                continue;
            }
            // ρ = floor(|k|), decided exactly on integers: ρ² ≤ kx² + ky² < (ρ + 1)².
            let q = (kx * kx + ky * ky) as u64;
            let mut rho = (q as f64).sqrt() as u64;
            while rho * rho > q {
                rho -= 1;
            }
            while (rho + 1) * (rho + 1) <= q {
                rho += 1;
            }
            if (rho as usize) < radius {
                let p = power[((ky + r) as usize) * side + (kx + r) as usize];
                let s = &mut sums[rho as usize];
                s.0 += p;
                s.1 += p * p;
                s.2 += 1;
            }
        }
    }
    sums.into_iter()
        .map(|(sum, squares, count)| {
            if count == 0 {
                return (0.0, 0.0);
            }
            let mean = sum / count as f64;
            let variance = (squares / count as f64 - mean * mean).max(0.0);
            (mean, if mean > 0.0 { variance / (mean * mean) } else { 0.0 })
        })
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Quiet;

    #[test]
    fn one_point_is_white_and_a_grid_is_zero_off_its_lattice() {
        let s = spectrum(&[vec![Point::new(0.3, 0.7)]], 4, &Quiet).unwrap();
        assert!(s.power.iter().all(|&p| (p - 1.0).abs() < 1e-12));
        // The 4 × 4 centred grid: P vanishes except where both kx and ky are multiples of 4.
        let grid: Vec<Point> =
            (0..16).map(|i| Point::new(((i % 4) as f64 + 0.5) / 4.0, ((i / 4) as f64 + 0.5) / 4.0)).collect();
        let s = spectrum(&[grid], 8, &Quiet).unwrap();
        for ky in -8i64..=8 {
            for kx in -8i64..=8 {
                let p = s.at(kx, ky);
                if kx % 4 == 0 && ky % 4 == 0 {
                    assert!((p - 16.0).abs() < 1e-9, "{kx} {ky}: {p}");
                } else {
                    assert!(p < 1e-20, "{kx} {ky}: {p}");
                }
            }
        }
    }

    #[test]
    fn radii_that_do_not_fit_are_refused() {
        assert!(check_radius(0).is_err());
        assert!(check_radius(max_radius()).is_ok());
        assert!(check_radius(max_radius() + 1).is_err());
        assert!(check_radius(usize::MAX).is_err());
    }
}
