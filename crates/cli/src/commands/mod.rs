pub mod arrangement;
pub mod compare;
pub mod discrepancy;
pub mod plot;
pub mod sample;
pub mod search;
