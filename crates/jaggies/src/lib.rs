//! Jaggies: exact half-plane discrepancy of supersampling patterns, and the tools around it.
//!
//! The pixel is the unit square `[0,1]²`; a sample set is a non-empty multiset of points in it
//! ([`SampleSet`]). [`discrepancy::discrepancy`] computes the half-plane discrepancy exactly, with a
//! witness half-plane. Every combinatorial decision goes through [`predicates`]; floating point is
//! used only for measured quantities in [`construct`].
#![forbid(unsafe_code)]

pub mod arrangement;
pub mod construct;
pub mod discrepancy;
pub mod dual;
pub mod error;
pub mod exact;
pub mod memory;
pub mod predicates;
pub mod progress;
pub mod sample_set;
pub mod sampling;
pub mod search;
pub mod text;

pub use discrepancy::{Algorithm, Discrepancy, Evaluator, Side, Through, Witness};
pub use error::Error;
pub use predicates::{Point, Sign};
pub use sample_set::{SampleSet, SampleSetError};
