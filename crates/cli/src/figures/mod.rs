//! Figures: SVG and PNG pictures the commands produce, each drawn once through [`painter::Painter`].

pub mod arrangement;
pub mod loglog;
pub mod painter;
pub mod pattern;
pub mod svg;
