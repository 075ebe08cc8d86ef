pub mod arrangement;
pub mod compare;
pub mod demo;
pub mod discrepancy;
pub mod plot;
pub mod render;
pub mod sample;
pub mod search;
