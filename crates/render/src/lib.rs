//! A small ray tracer for comparing supersampling patterns: cameras, shapes, materials and lights,
//! scenes (built-in and TOML), rendering with any pattern per pixel, image output, and analytic
//! references. Library only: no command line, no terminal.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod camera;
pub mod image;
pub mod material;
pub mod math;
pub mod reference;
pub mod render;
pub mod scene;
pub mod shape;
