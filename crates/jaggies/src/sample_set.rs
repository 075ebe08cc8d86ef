//! Sample sets: non-empty multisets of points of the pixel `[0,1]²`, validated on construction, and
//! their distinct points with multiplicities.

use crate::predicates::{lex_key, Point};
use std::fmt;

/// A non-empty sequence of points, each with finite coordinates in `[0, 1]`. Duplicates are allowed
/// and count with multiplicity. `-0.0` is stored as `0.0`.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleSet {
    points: Vec<Point>,
}

/// Why a list of points is not a sample set.
#[derive(Clone, Debug, PartialEq)]
pub enum SampleSetError {
    Empty,
    NotFinite { index: usize, value: f64 },
    OutOfPixel { index: usize, axis: char, value: f64 },
}

impl fmt::Display for SampleSetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SampleSetError::Empty => write!(f, "the sample set is empty: at least one point is needed"),
            SampleSetError::NotFinite { index, value } => {
                write!(f, "point {}: coordinate {value} is not a finite number", index + 1)
            }
            SampleSetError::OutOfPixel { index, axis, value } => {
                write!(f, "point {}: {axis} = {value} is outside the pixel [0, 1]", index + 1)
            }
        }
    }
}

impl std::error::Error for SampleSetError {}

/// Checks one coordinate; shared by [`SampleSet::new`] and the text reader, which reports the line.
pub(crate) fn check_coordinate(index: usize, axis: char, value: f64) -> Result<f64, SampleSetError> {
    if !value.is_finite() {
        return Err(SampleSetError::NotFinite { index, value });
    }
    if !(0.0..=1.0).contains(&value) {
        return Err(SampleSetError::OutOfPixel { index, axis, value });
    }
    // `-0.0 + 0.0 == +0.0`: one zero, so that printing and hashing see one value.
    Ok(value + 0.0)
}

impl SampleSet {
    pub fn new(points: Vec<Point>) -> Result<SampleSet, SampleSetError> {
        if points.is_empty() {
            return Err(SampleSetError::Empty);
        }
        let mut points = points;
        for (index, p) in points.iter_mut().enumerate() {
            p.x = check_coordinate(index, 'x', p.x)?;
            p.y = check_coordinate(index, 'y', p.y)?;
        }
        Ok(SampleSet { points })
    }

    /// From `(x, y)` pairs.
    pub fn from_xy(xy: &[[f64; 2]]) -> Result<SampleSet, SampleSetError> {
        SampleSet::new(xy.iter().map(|&[x, y]| Point::new(x, y)).collect())
    }

    pub fn points(&self) -> &[Point] {
        &self.points
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a sample set has at least one point.
    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn into_points(self) -> Vec<Point> {
        self.points
    }
}

/// The distinct points of a sample set in lexicographic order, each with its multiplicity.
#[derive(Clone, Debug, Default)]
pub struct Distinct {
    pub points: Vec<Point>,
    pub weights: Vec<u32>,
    /// Total multiplicity: the `n` of the sample set.
    pub n: u32,
}

impl Distinct {
    pub fn new(points: &[Point]) -> Distinct {
        let mut distinct = Distinct { points: Vec::with_capacity(points.len()), weights: Vec::new(), n: 0 };
        distinct.refill(points);
        distinct
    }

    /// Makes `self` the distinct points of `points`, reusing its buffers.
    pub fn refill(&mut self, points: &[Point]) {
        self.points.clear();
        self.points.extend_from_slice(points);
        // Integer keys order pixel points lexicographically (sample sets hold no -0.0).
        self.points.sort_unstable_by_key(|&p| lex_key(p));
        self.weights.clear();
        let mut kept = 0;
        for k in 0..self.points.len() {
            let p = self.points[k];
            if kept > 0 && self.points[kept - 1] == p {
                self.weights[kept - 1] += 1;
            } else {
                self.points[kept] = p;
                self.weights.push(1);
                kept += 1;
            }
        }
        self.points.truncate(kept);
        self.n = points.len() as u32;
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}
