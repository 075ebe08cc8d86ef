pub mod discrepancy;
