//! The crate's error type: every error names the file and line, or the field, it is about.
//!
//! ```
//! use wecstudy::Error;
//! let e = Error::parse("sphere.1", 12, "expected 4 numbers, found 3");
//! assert_eq!(e.to_string(), "sphere.1:12: expected 4 numbers, found 3");
//! ```

use std::fmt::Display;

/// Everything that can go wrong on bad input or a failing computation.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A line of an input file could not be read.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// The file's path as given by the user (or a built-in name).
        file: String,
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// A whole file is wrong or unreadable (missing, wrong kind, incomplete).
    #[error("{file}: {message}")]
    File {
        /// The file's path.
        file: String,
        /// What was wrong.
        message: String,
    },
    /// A parameter has a value outside its domain; `field` names it as the user wrote it.
    #[error("invalid `{field}`: {message}")]
    Invalid {
        /// The parameter's name (e.g. `sea.hs_m`, `--period`).
        field: String,
        /// What was wrong.
        message: String,
    },
    /// A numerical method failed (fit infeasible, solver blew up).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl Error {
    /// An error at `line` (1-based) of `file`.
    pub fn parse(file: impl Display, line: usize, message: impl Display) -> Self {
        Error::Parse {
            file: file.to_string(),
            line,
            message: message.to_string(),
        }
    }
    /// An error about the whole of `file`.
    pub fn file(file: impl Display, message: impl Display) -> Self {
        Error::File {
            file: file.to_string(),
            message: message.to_string(),
        }
    }
    /// A parameter `field` with a bad value.
    pub fn invalid(field: impl Display, message: impl Display) -> Self {
        Error::Invalid {
            field: field.to_string(),
            message: message.to_string(),
        }
    }
    /// A numerical failure.
    pub fn numerical(message: impl Display) -> Self {
        Error::Numerical(message.to_string())
    }
}

/// A number for a message: as Rust writes it when that is short (`8.4`, `-0.0075`), else in
/// scientific notation (`1e300`, not the 301 digits `{}` would write).
pub fn num(x: f64) -> String {
    let s = x.to_string();
    if s.len() > 24 { format!("{x:e}") } else { s }
}

/// `Result` with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
