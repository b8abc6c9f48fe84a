//! The two kinds of failure the CLI reports, mapped to exit codes 2 and 1.

use std::fmt::Display;

/// A failure of a command.
#[derive(Debug)]
pub enum CliError {
    /// Bad usage or bad input (exit code 2): the message names the file/field and the reason.
    Usage(String),
    /// Something that should not happen (exit code 1).
    Internal(String),
    /// The reader of our output went away (e.g. `| head`): stop quietly.
    BrokenPipe,
}

/// Shorthand for a usage error.
pub fn usage(msg: impl Display) -> CliError {
    CliError::Usage(msg.to_string())
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            CliError::BrokenPipe
        } else {
            CliError::Internal(format!("writing output: {e}"))
        }
    }
}

impl From<cdpr::ModelError> for CliError {
    fn from(e: cdpr::ModelError) -> Self {
        CliError::Usage(e.to_string())
    }
}

impl From<cdpr::request::RequestError> for CliError {
    fn from(e: cdpr::request::RequestError) -> Self {
        CliError::Usage(e.to_string())
    }
}
