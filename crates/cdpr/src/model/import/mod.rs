//! Importing robot models users already have (SPEC §7.4): converters from other tools'
//! files to a [`RobotSpec`](crate::RobotSpec), validated, with notes on what was not mapped.
//!
//! - [`caspr`]: CASPR's bodies and cables XML (single rigid body, spatial or planar).
//!
//! A converter returns typed errors ([`ImportError`]) that name the file, the line and the
//! element; it never prints. What each mapping covers is in `docs/import.md`.

pub mod caspr;

use thiserror::Error;

use crate::ModelError;

/// A model file that cannot be converted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImportError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// File name as given.
        file: String,
        /// Operating-system reason.
        reason: String,
    },
    /// Not well-formed XML.
    #[error("{file}:{line}:{column}: malformed XML: {reason}")]
    Xml {
        /// File name as given.
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// The parser's message.
        reason: String,
    },
    /// A missing, misplaced or unreadable element, attribute or value.
    #[error("{file}:{line}: <{element}>: {reason}")]
    Element {
        /// File name as given.
        file: String,
        /// 1-based line of the element (of its parent when it is missing).
        line: u32,
        /// The element's tag (and attribute, as `tag@attribute`).
        element: String,
        /// What is wrong.
        reason: String,
    },
    /// Well-formed, but a model this converter does not handle (several links, a joint or
    /// cable type without an equivalent, multi-segment routing, pulleys).
    #[error("{file}:{line}: <{element}>: not supported: {reason}")]
    Unsupported {
        /// File name as given.
        file: String,
        /// 1-based line of the element.
        line: u32,
        /// The element's tag.
        element: String,
        /// What is not supported, and why.
        reason: String,
    },
    /// The converted model is not a valid robot (e.g. an anchor on its attachment).
    #[error("converted model: {0}")]
    Invalid(#[from] ModelError),
}
