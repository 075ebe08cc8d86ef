//! Figures: small SVG and PNG writers for the pictures the commands produce.

pub mod arrangement;
pub mod svg;
