//! Progress and cancellation of long work.
//!
//! A long computation (a large discrepancy, a search, an optimisation, a render) reports the units
//! of work it finishes to a [`Progress`], from whichever threads do the work, and stops early with
//! [`Cancelled`] when the progress asks it to. Front ends implement it: a terminal progress bar, a
//! Python callback that checks for Ctrl-C, a web page's Stop button. Any `Fn(u64) -> bool + Sync`
//! closure is a `Progress`; [`Quiet`] reports nowhere and never cancels.
//!
//! Cancellation is cooperative: work checks between units (a centre's sweep, a candidate set), so
//! it stops within one unit. A cancelled computation returns no partial result.

use std::fmt;

/// Receives the units of work a computation finishes, and may ask it to stop.
pub trait Progress: Sync {
    /// `units` more units are done. Returns `false` to ask the computation to stop.
    fn advance(&self, units: u64) -> bool;
}

impl<F: Fn(u64) -> bool + Sync> Progress for F {
    fn advance(&self, units: u64) -> bool {
        self(units)
    }
}

/// No progress reports, never cancelled.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Progress for Quiet {
    fn advance(&self, _units: u64) -> bool {
        true
    }
}

/// A computation stopped because its [`Progress`] asked it to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cancelled;

impl fmt::Display for Cancelled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("cancelled")
    }
}

impl std::error::Error for Cancelled {}
