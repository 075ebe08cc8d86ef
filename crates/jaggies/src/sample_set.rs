//! Sample sets: non-empty multisets of points of the pixel `[0,1]²`, validated on construction, and
//! (inside the crate) their distinct points with multiplicities.

use crate::predicates::{lex_key, Point};
use std::fmt;

/// A non-empty sequence of points, each with finite coordinates in `[0, 1]`. Duplicates are allowed
/// and count with multiplicity. `-0.0` is stored as `0.0`.
///
/// ```
/// use jaggies::{Point, SampleSet};
///
/// let a = SampleSet::new(vec![Point::new(0.5, 0.5), Point::new(0.25, 1.0)]).unwrap();
/// let b = SampleSet::try_from(&[[0.5, 0.5], [0.25, 1.0]][..]).unwrap();
/// let c: SampleSet = "0.5 0.5\n0.25 1\n".parse().unwrap();
/// assert!(a == b && b == c && a.len() == 2);
/// assert!(SampleSet::try_from(&[[0.5, 1.5]][..]).is_err()); // outside the pixel
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SampleSet {
    points: Vec<Point>,
}

/// Why a list of points is not a sample set.
#[derive(Clone, Debug, PartialEq)]
pub enum SampleSetError {
    /// No points: a sample set has at least one.
    Empty,
    /// A coordinate (of the point at 0-based `index`) is NaN or infinite.
    NotFinite {
        /// The point's position in the input, from 0.
        index: usize,
        /// `'x'` or `'y'`.
        axis: char,
        /// The coordinate.
        value: f64,
    },
    /// A coordinate is outside `[0, 1]`.
    OutOfPixel {
        /// The point's position in the input, from 0.
        index: usize,
        /// `'x'` or `'y'`.
        axis: char,
        /// The coordinate.
        value: f64,
    },
}

impl fmt::Display for SampleSetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SampleSetError::Empty => write!(f, "the sample set is empty: at least one point is needed"),
            SampleSetError::NotFinite { index, axis, value } => {
                write!(f, "point {}: {axis} = {} is not a finite number", index + 1, Short(*value))
            }
            SampleSetError::OutOfPixel { index, axis, value } => {
                write!(f, "point {}: {axis} = {} is outside the pixel [0, 1]", index + 1, Short(*value))
            }
        }
    }
}

impl std::error::Error for SampleSetError {}

/// A double as the shortest text that reads back to it, with an exponent when that is shorter
/// (`-1e-300`, not three hundred zeros) and no `.0` on integers (`2`, as the user wrote it).
struct Short(f64);

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = format!("{:?}", self.0);
        f.write_str(text.strip_suffix(".0").unwrap_or(&text))
    }
}

/// Checks one coordinate; shared by [`SampleSet::new`] and the text reader, which reports the line.
pub(crate) fn check_coordinate(index: usize, axis: char, value: f64) -> Result<f64, SampleSetError> {
    if !value.is_finite() {
        return Err(SampleSetError::NotFinite { index, axis, value });
    }
    if !(0.0..=1.0).contains(&value) {
        return Err(SampleSetError::OutOfPixel { index, axis, value });
    }
    // `-0.0 + 0.0 == +0.0`: one zero, so that printing and hashing see one value.
    Ok(value + 0.0)
}

impl SampleSet {
    /// The points as a sample set, or why they are not one.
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

    /// The points, in the order given.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The number of points, with multiplicity.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a sample set has at least one point.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The number of distinct points (duplicates counted once), which is what the algorithms' cost
    /// depends on.
    pub fn distinct_count(&self) -> usize {
        Distinct::new(&self.points).len()
    }

    /// The points, given back.
    pub fn into_points(self) -> Vec<Point> {
        self.points
    }
}

impl TryFrom<Vec<Point>> for SampleSet {
    type Error = SampleSetError;
    fn try_from(points: Vec<Point>) -> Result<SampleSet, SampleSetError> {
        SampleSet::new(points)
    }
}

impl TryFrom<&[Point]> for SampleSet {
    type Error = SampleSetError;
    fn try_from(points: &[Point]) -> Result<SampleSet, SampleSetError> {
        SampleSet::new(points.to_vec())
    }
}

impl TryFrom<&[[f64; 2]]> for SampleSet {
    type Error = SampleSetError;
    fn try_from(xy: &[[f64; 2]]) -> Result<SampleSet, SampleSetError> {
        SampleSet::from_xy(xy)
    }
}

impl TryFrom<Vec<[f64; 2]>> for SampleSet {
    type Error = SampleSetError;
    fn try_from(xy: Vec<[f64; 2]>) -> Result<SampleSet, SampleSetError> {
        SampleSet::from_xy(&xy)
    }
}

/// The text format of [`crate::text`]: one point `x y` per line.
impl std::str::FromStr for SampleSet {
    type Err = crate::text::ParseError;
    fn from_str(text: &str) -> Result<SampleSet, crate::text::ParseError> {
        crate::text::parse_points(text)
    }
}

impl AsRef<[Point]> for SampleSet {
    fn as_ref(&self) -> &[Point] {
        &self.points
    }
}

/// The distinct points of a sample set in lexicographic order, each with its multiplicity.
#[derive(Clone, Debug, Default)]
pub(crate) struct Distinct {
    pub(crate) points: Vec<Point>,
    pub(crate) weights: Vec<u32>,
    /// Total multiplicity: the `n` of the sample set.
    pub(crate) n: u32,
}

impl Distinct {
    pub(crate) fn new(points: &[Point]) -> Distinct {
        let mut distinct = Distinct { points: Vec::with_capacity(points.len()), weights: Vec::new(), n: 0 };
        distinct.refill(points);
        distinct
    }

    /// Makes `self` the distinct points of `points`, reusing its buffers.
    pub(crate) fn refill(&mut self, points: &[Point]) {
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

    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;

    /// Regression: a tiny coordinate was printed with three hundred zeros.
    #[test]
    fn messages_print_coordinates_as_the_shortest_text() {
        let message = |x: f64| SampleSet::from_xy(&[[0.5, 0.5], [x, 0.5]]).unwrap_err().to_string();
        assert_eq!(message(-1e-300), "point 2: x = -1e-300 is outside the pixel [0, 1]");
        assert_eq!(message(2.0), "point 2: x = 2 is outside the pixel [0, 1]");
        assert_eq!(message(1.5), "point 2: x = 1.5 is outside the pixel [0, 1]");
        assert_eq!(message(f64::NAN), "point 2: x = NaN is not a finite number");
        assert_eq!(message(f64::NEG_INFINITY), "point 2: x = -inf is not a finite number");
        let y = SampleSet::from_xy(&[[0.5, 1.0 + f64::EPSILON]]).unwrap_err().to_string();
        assert_eq!(y, "point 1: y = 1.0000000000000002 is outside the pixel [0, 1]");
    }
}
