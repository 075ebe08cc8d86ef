//! The generators: determinism, range, and the structural properties each kind promises
//! (stratification, n-rooks, (0,m,2)-nets), and the textbook values of the classic sequences.

use jaggies::sampling::{layout, Kind};
use jaggies::Point;

/// The points of a pattern.
fn generate(kind: Kind, n: usize, seed: u64) -> Vec<Point> {
    jaggies::sampling::generate(kind, n, seed).expect("a valid size").into_points()
}

const SIZES: [usize; 12] = [1, 2, 3, 4, 7, 9, 12, 16, 25, 36, 64, 100];

#[test]
fn same_kind_n_and_seed_give_the_same_bits_and_points_stay_in_the_pixel() {
    for kind in Kind::ALL {
        for n in SIZES {
            for seed in [0u64, 1, 12345] {
                let a = generate(kind, n, seed);
                let b = generate(kind, n, seed);
                assert_eq!(a.len(), n, "{kind} n={n}");
                for (p, q) in a.iter().zip(&b) {
                    assert_eq!((p.x.to_bits(), p.y.to_bits()), (q.x.to_bits(), q.y.to_bits()), "{kind} n={n}");
                    assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y), "{kind} n={n}: {p:?}");
                    assert!(p.x.is_sign_positive() && p.y.is_sign_positive());
                }
            }
            if kind.is_random() && n >= 4 {
                assert_ne!(generate(kind, n, 1), generate(kind, n, 2), "{kind} n={n}: the seed should matter");
            } else if !kind.is_random() {
                assert_eq!(generate(kind, n, 1), generate(kind, n, 2), "{kind} n={n}: the seed should not matter");
            }
        }
    }
}

#[test]
fn layouts_are_the_most_square_factorisations() {
    assert_eq!(layout(16), (4, 4));
    assert_eq!(layout(12), (3, 4));
    assert_eq!(layout(7), (1, 7));
    assert_eq!(layout(1), (1, 1));
    assert_eq!(layout(50), (5, 10));
    for n in 1..200 {
        let (r, c) = layout(n);
        assert_eq!(r * c, n);
        assert!(r <= c);
        assert!(((r + 1)..=((n as f64).sqrt() as usize)).all(|d| n % d != 0), "n={n}");
    }
}

/// Counts of points per cell of an `rows × columns` subdivision of the pixel.
fn cell_counts(points: &[Point], rows: usize, columns: usize) -> Vec<usize> {
    let mut counts = vec![0; rows * columns];
    for p in points {
        let i = (p.x * columns as f64).floor() as usize;
        let j = (p.y * rows as f64).floor() as usize;
        counts[j * columns + i] += 1;
    }
    counts
}

fn one_per_cell(points: &[Point], rows: usize, columns: usize) -> bool {
    cell_counts(points, rows, columns).iter().all(|&c| c == 1)
}

#[test]
fn stratified_kinds_have_their_strata() {
    for n in SIZES {
        let (r, c) = layout(n);
        for seed in 0..20u64 {
            let jittered = generate(Kind::Jittered, n, seed);
            assert!(one_per_cell(&jittered, r, c), "jittered n={n} seed={seed}: one point per cell");
            let rooks = generate(Kind::NRooks, n, seed);
            assert!(one_per_cell(&rooks, 1, n) && one_per_cell(&rooks, n, 1), "nrooks n={n} seed={seed}");
            for kind in [Kind::MultiJitter, Kind::Cmj] {
                let p = generate(kind, n, seed);
                assert!(one_per_cell(&p, r, c), "{kind} n={n} seed={seed}: one point per cell");
                assert!(one_per_cell(&p, 1, n) && one_per_cell(&p, n, 1), "{kind} n={n} seed={seed}: n-rooks");
            }
        }
        let g = generate(Kind::Grid, n, 0);
        assert!(one_per_cell(&g, r, c));
        for (k, p) in g.iter().enumerate() {
            let (i, j) = (k % c, k / c);
            assert_eq!(*p, Point::new((i as f64 + 0.5) / c as f64, (j as f64 + 0.5) / r as f64));
        }
    }
}

/// Whether `points` (2^m of them) form a (0,m,2)-net: every elementary interval
/// [a/2^k, (a+1)/2^k) × [b/2^(m−k), (b+1)/2^(m−k)) holds exactly one point.
fn is_net(points: &[Point]) -> bool {
    let m = points.len().trailing_zeros() as usize;
    assert_eq!(points.len(), 1 << m);
    (0..=m).all(|k| one_per_cell(points, 1 << (m - k), 1 << k))
}

#[test]
fn hammersley_and_sobol_are_nets() {
    for m in 0..=10 {
        let n = 1 << m;
        assert!(is_net(&generate(Kind::Hammersley, n, 0)), "hammersley 2^{m}");
        assert!(is_net(&generate(Kind::SobolUnscrambled, n, 0)), "sobol 2^{m}");
        for seed in 0..10u64 {
            assert!(is_net(&generate(Kind::Sobol, n, seed)), "owen-scrambled sobol 2^{m} seed {seed}");
        }
    }
    // Not every set is a net: random points are not.
    assert!(!is_net(&generate(Kind::Random, 64, 0)));
}

#[test]
fn classic_sequences_start_with_their_textbook_values() {
    let close = |p: Point, x: f64, y: f64| (p.x - x).abs() < 1e-15 && (p.y - y).abs() < 1e-15;
    // Halton (bases 2 and 3) from i = 1: (1/2, 1/3), (1/4, 2/3), (3/4, 1/9), (1/8, 4/9), (5/8, 7/9).
    let h = generate(Kind::Halton, 5, 0);
    let expected = [(0.5, 1.0 / 3.0), (0.25, 2.0 / 3.0), (0.75, 1.0 / 9.0), (0.125, 4.0 / 9.0), (0.625, 7.0 / 9.0)];
    for (p, (x, y)) in h.iter().zip(expected) {
        assert!(close(*p, x, y), "{p:?} vs ({x}, {y})");
    }
    // Hammersley n = 8: (i/8, radical inverse of i in base 2).
    let expected = [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875];
    for (i, p) in generate(Kind::Hammersley, 8, 0).iter().enumerate() {
        assert!(close(*p, i as f64 / 8.0, expected[i]), "{p:?}");
    }
    // Sobol' (Joe and Kuo's first points, Gray-code order).
    let expected = [
        (0.0, 0.0),
        (0.5, 0.5),
        (0.75, 0.25),
        (0.25, 0.75),
        (0.375, 0.375),
        (0.875, 0.875),
        (0.625, 0.125),
        (0.125, 0.625),
    ];
    for (p, (x, y)) in generate(Kind::SobolUnscrambled, 8, 0).iter().zip(expected) {
        assert!(close(*p, x, y), "{p:?} vs ({x}, {y})");
    }
    // Fibonacci lattice for n = F_7 = 13: (i/13, (8 i mod 13)/13).
    for (i, p) in generate(Kind::Fibonacci, 13, 0).iter().enumerate() {
        assert!(close(*p, i as f64 / 13.0, ((8 * i) % 13) as f64 / 13.0), "{p:?}");
    }
    // R2: 1/2 + i (1/g, 1/g²) mod 1 with g³ = g + 1.
    let g: f64 = 1.324_717_957_244_746;
    assert!((g * g * g - g - 1.0).abs() < 1e-14);
    let p = generate(Kind::R2, 2, 0);
    assert!(close(p[0], (0.5 + 1.0 / g).fract(), (0.5 + 1.0 / (g * g)).fract()));
}

#[test]
fn scrambled_halton_keeps_the_first_digit_strata() {
    // Each digit is permuted, so the first base-2 digit still alternates and, over 6 consecutive
    // points from a multiple of 6, the first base-2 and base-3 digits take every value once.
    for seed in 0..10 {
        let h = generate(Kind::HaltonScrambled, 12, seed);
        for block in h[5..11].chunks(6) {
            assert!(one_per_cell(block, 3, 2), "seed {seed}: {block:?}");
        }
    }
}
