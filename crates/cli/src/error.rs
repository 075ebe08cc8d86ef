//! Errors of the command line and their exit codes: 2 for bad input or usage, 1 for internal errors.

use std::fmt;

#[derive(Debug)]
pub enum CliError {
    /// Bad input, bad usage, or a request the tool refuses (exit code 2).
    Input(String),
    /// Something that should not happen, or the system failing us (exit code 1).
    Internal(String),
    /// Standard output was closed by its reader (`| head`): stop quietly, exit code 0.
    BrokenPipe,
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 1,
            CliError::BrokenPipe => 0,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Internal(m) => f.write_str(m),
            CliError::BrokenPipe => f.write_str("standard output was closed"),
        }
    }
}

pub fn input(message: impl Into<String>) -> CliError {
    CliError::Input(message.into())
}

pub fn internal(message: impl Into<String>) -> CliError {
    CliError::Internal(message.into())
}

pub type Result<T> = std::result::Result<T, CliError>;

/// The library's errors: bad input and refusals are the user's (exit code 2), a cancellation is an
/// interruption (exit code 1, like an internal stop).
impl From<jaggies::Error> for CliError {
    fn from(e: jaggies::Error) -> CliError {
        if e.is_input() {
            CliError::Input(e.to_string())
        } else {
            CliError::Internal(e.to_string())
        }
    }
}

impl From<jaggies::progress::Cancelled> for CliError {
    fn from(_: jaggies::progress::Cancelled) -> CliError {
        CliError::Internal("cancelled".into())
    }
}
