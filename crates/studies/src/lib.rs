//! The studies behind Jaggies' command line, for every front end: which samples a render uses
//! ([`patterns`]), the comparison of every pattern by exact discrepancy ([`compare`]), the demo
//! that renders scenes with them and measures the errors ([`demo`]), and the figures that show
//! them ([`figures`], as PNG or SVG).
//!
//! Each study returns data (tables, images, reports) that writes itself up (Markdown, CSV, JSON,
//! pictures); a front end parses arguments, shows progress and writes the files. The command line,
//! the Python package and the explorer page therefore print the same numbers and draw the same
//! pictures.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod atlas;
pub mod compare;
pub mod demo;
pub mod figures;
pub mod patterns;
pub mod predict;
pub mod progressive;
pub mod scaling;
