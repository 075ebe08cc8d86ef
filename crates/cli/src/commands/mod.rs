pub mod arrangement;
pub mod discrepancy;
