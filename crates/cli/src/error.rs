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
        match e {
            jaggies::Error::InvalidArgument { name, message } => {
                CliError::Input(format!("{}: {message}", option_names(name)))
            }
            e if e.is_input() => CliError::Input(e.to_string()),
            e => CliError::Internal(e.to_string()),
        }
    }
}

/// The library's argument names as the command line's options: `candidates` is `--candidates`,
/// `search_seeds` `--search-seeds`, `n` `-n`; lists such as `width and height` keep their words.
fn option_names(name: &str) -> String {
    name.split(' ')
        .map(|word| {
            let (bare, comma) = word.strip_suffix(',').map_or((word, ""), |w| (w, ","));
            match bare {
                "and" => word.to_string(),
                "n" => format!("-n{comma}"),
                _ => format!("--{}{comma}", bare.replace('_', "-")),
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

impl From<jaggies::progress::Cancelled> for CliError {
    fn from(_: jaggies::progress::Cancelled) -> CliError {
        CliError::Internal("cancelled".into())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn library_argument_names_become_options() {
        assert_eq!(super::option_names("candidates"), "--candidates");
        assert_eq!(super::option_names("n"), "-n");
        assert_eq!(
            super::option_names("seeds, search_seeds and candidates"),
            "--seeds, --search-seeds and --candidates"
        );
    }
}
