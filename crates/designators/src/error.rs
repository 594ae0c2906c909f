//! The one error type of the crate: authoring mistakes and malformed text.

use crate::Kind;

/// Where in a text a parse error happened.
///
/// Lines and columns count from 1; columns count characters, not bytes;
/// `offset` is the byte offset into the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Position {
    /// Line, from 1.
    pub line: u32,
    /// Column in characters, from 1.
    pub column: u32,
    /// Byte offset into the input, from 0.
    pub offset: usize,
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Everything that can go wrong in this crate.
///
/// A designator that has no (more) groundings is *not* an error: the
/// resolver answers `Ok(None)` and the plan decides what that means.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignatorError {
    /// The designator text is malformed. Fix the text at `position`.
    #[error("designator syntax error at {position}: {message}")]
    Parse {
        /// Where the error is.
        position: Position,
        /// What was expected or found there.
        message: String,
    },
    /// No reasoning rule is registered for this kind and type. Register one
    /// with [`Rules::register`](crate::Rules::register) or
    /// [`Rules::register_any`](crate::Rules::register_any).
    #[error("no reasoning rule for {kind} designators of type {}", type_name.as_deref().unwrap_or("<none>"))]
    NoRule {
        /// The kind of the designator.
        kind: Kind,
        /// The value of its `type` key, if it has a symbol there.
        type_name: Option<String>,
    },
}
