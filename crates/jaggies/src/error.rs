//! Why a computation gave no result: one error type for the library's fallible calls, so that every
//! front end maps it the same way (bad input to exit code 2, HTTP 400 or `ValueError`).

use crate::arrangement::TooLarge;
use crate::progress::Cancelled;
use crate::sample_set::SampleSetError;
use crate::text::ParseError;
use std::fmt;

/// Why a computation gave no result.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The points are not a sample set.
    SampleSet(SampleSetError),
    /// The text is not a sample set; the error names the line.
    Parse(ParseError),
    /// An argument is outside its range, by name (`candidates`, `n`, ...).
    InvalidArgument {
        /// The argument's name.
        name: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The computation needs more memory than it may use.
    TooLarge(TooLarge),
    /// Its [`crate::progress::Progress`] asked the computation to stop.
    Cancelled,
    /// The system refused a resource the computation needs (threads), not the caller's doing.
    System(String),
}

impl Error {
    /// Whether the error is the input's or the caller's doing (bad input, a refused size), rather
    /// than a cancellation or the system's failure.
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Cancelled | Error::System(_))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::SampleSet(e) => e.fmt(f),
            Error::Parse(e) => e.fmt(f),
            Error::InvalidArgument { name, message } => write!(f, "{name}: {message}"),
            Error::TooLarge(e) => e.fmt(f),
            Error::Cancelled => f.write_str("cancelled"),
            Error::System(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {}

impl From<SampleSetError> for Error {
    fn from(e: SampleSetError) -> Error {
        Error::SampleSet(e)
    }
}

impl From<ParseError> for Error {
    fn from(e: ParseError) -> Error {
        Error::Parse(e)
    }
}

impl From<TooLarge> for Error {
    fn from(e: TooLarge) -> Error {
        Error::TooLarge(e)
    }
}

impl From<Cancelled> for Error {
    fn from(_: Cancelled) -> Error {
        Error::Cancelled
    }
}
