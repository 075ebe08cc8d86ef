//! Vertex levels, by walking every line of the arrangement from left to right.
//!
//! # Design note
//!
//! *What.* The level of a crossing is the number of dual lines strictly above it, counted with
//! multiplicity; by the order-preserving property of the duality, the number of sample points
//! strictly below the primal line through the crossing's points. With it goes the number of sample
//! points on that line (the multiplicities of all dual lines through the crossing).
//!
//! *How.* For each line `ℓ`: count, in `O(n)`, the lines above `ℓ` at `x = −∞` (the order at
//! infinity). Then walk `ℓ` through the DCEL from its left end to its right end. At a crossing `v`,
//! the other lines through `v` cross `ℓ` there: those less steep than `ℓ` were above it just before
//! `v` and are below after, the steeper ones the reverse. So
//! `level(v) = above_before − (less steep through v)` and
//! `above_after = level(v) + (steeper through v)`, all with multiplicity.
//!
//! The lines through `v` are read off half a turn of the rotation around it: counter-clockwise from
//! `ℓ`'s backward half-edge to its forward one, each other line through `v` is passed exactly once,
//! by its forward half (pointing right, below `ℓ`) if it is less steep than `ℓ`, by its backward half
//! (pointing left, below `ℓ`) if it is steeper. So the parity of the half-edge handles says which,
//! and the rotation ends at `ℓ`'s continuation.
//!
//! *Speed.* The walks are chains of dependent loads through an arrangement far larger than the
//! caches, so they are bound by memory latency; the walks of `INTERLEAVED` lines advance in
//! lockstep on one thread so that their cache misses overlap.
//!
//! *Complexity.* A crossing of `k` lines is reached by `k` walks, each passing `k` half-edges:
//! `O(Σ k²)`, which is `O(n²)` for any point set (`Σ k² ≤ 2·(number of point pairs) + Σ k`). Every
//! walk that reaches a vertex computes the same level; in debug builds `levels` checks that they
//! agree.

use super::{Arrangement, HalfEdgeId, VertexId, VertexKind};
use crate::predicates::cmp_dual_at_minus_infinity;
use std::cmp::Ordering;

/// Levels of the vertices of an arrangement (frame vertices get 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Levels {
    /// Per vertex: the dual lines strictly above it (low 32 bits) and through it (high 32 bits),
    /// with multiplicity, packed so that a walk writes one word per vertex.
    packed: Vec<u64>,
}

/// Lines walked at once on one thread.
pub(crate) const INTERLEAVED: usize = 8;

const UNSET: u64 = u64::MAX;

impl Levels {
    /// Bytes for the levels of `vertices` vertices.
    pub(crate) fn bytes_for(vertices: usize) -> usize {
        8 * vertices
    }

    /// Dual lines strictly above vertex `v` (sample points strictly below its primal line).
    #[inline]
    pub fn level(&self, v: VertexId) -> u32 {
        self.level_at(v.index())
    }

    /// [`Levels::level`] by vertex index.
    #[inline]
    pub(crate) fn level_at(&self, v: usize) -> u32 {
        self.packed[v] as u32
    }

    /// Dual lines through vertex `v` (sample points on its primal line).
    #[inline]
    pub fn on(&self, v: VertexId) -> u32 {
        self.on_at(v.index())
    }

    /// [`Levels::on`] by vertex index.
    #[inline]
    pub(crate) fn on_at(&self, v: usize) -> u32 {
        (self.packed[v] >> 32) as u32
    }

    /// The largest level and the sum of all levels, over the crossings.
    pub fn statistics(&self, arrangement: &Arrangement) -> (u32, u64) {
        let mut max = 0;
        let mut sum = 0u64;
        for (v, kind) in arrangement.vertex_kinds().iter().enumerate() {
            if matches!(kind, VertexKind::Crossing(..)) {
                max = max.max(self.level_at(v));
                sum += self.level_at(v) as u64;
            }
        }
        (max, sum)
    }
}

/// One line's walk: the line, the half-edge of it just walked, and the lines above it there.
#[derive(Clone, Copy)]
struct Walk {
    line: u32,
    along: HalfEdgeId,
    above: u32,
}

/// The level of every crossing of the arrangement.
pub(crate) fn levels(arrangement: &Arrangement) -> Levels {
    let dcel = arrangement.dcel();
    let lines = arrangement.lines();
    let weights = arrangement.multiplicity();
    let mut packed = vec![UNSET; dcel.vertex_count()];
    let start = |k: usize| -> Walk {
        let r = lines[k];
        let above: u32 = lines
            .iter()
            .zip(weights)
            .filter(|(&s, _)| cmp_dual_at_minus_infinity(s, r) == Ordering::Greater)
            .map(|(_, &w)| w)
            .sum();
        let first = dcel
            .around(arrangement.left_end[k])
            .find(|&h| arrangement.edge_line(h.edge()) == k as u32)
            .expect("a line's left end has the line's first edge");
        Walk { line: k as u32, along: first, above }
    };
    let mut next_line = 0;
    let mut walks: Vec<Walk> = Vec::with_capacity(INTERLEAVED);
    while next_line < lines.len() || !walks.is_empty() {
        while walks.len() < INTERLEAVED && next_line < lines.len() {
            walks.push(start(next_line));
            next_line += 1;
        }
        // One vertex of each walk; finished walks leave the set.
        let mut i = 0;
        while i < walks.len() {
            let walk = &mut walks[i];
            let v = dcel.destination(walk.along);
            if v == arrangement.right_end[walk.line as usize] {
                walks.swap_remove(i);
                continue;
            }
            // Half a turn counter-clockwise from the line's backward half to its forward half.
            let (mut less_steep, mut steeper) = (0u32, 0u32);
            let mut g = dcel.rotate_ccw(walk.along.twin());
            while arrangement.edge_line(g.edge()) != walk.line {
                let w = weights[arrangement.edge_line(g.edge()) as usize];
                if g.is_forward() {
                    less_steep += w;
                } else {
                    steeper += w;
                }
                g = dcel.rotate_ccw(g);
            }
            debug_assert!(g.is_forward(), "half a turn ends on the line's forward half");
            let level = walk.above - less_steep;
            let on = weights[walk.line as usize] + less_steep + steeper;
            let value = (on as u64) << 32 | level as u64;
            let slot = &mut packed[v.index()];
            debug_assert!(*slot == UNSET || *slot == value, "walks disagree on the level of {v:?}");
            *slot = value;
            walk.above = level + steeper;
            walk.along = g;
            i += 1;
        }
    }
    for slot in packed.iter_mut() {
        if *slot == UNSET {
            *slot = 0; // frame vertices
        }
    }
    Levels { packed }
}
