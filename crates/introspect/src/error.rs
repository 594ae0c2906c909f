//! The one error type of the crate: malformed or ill-formed queries.

pub use prospect_designators::Position;

/// What can go wrong when parsing or checking a query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntrospectError {
    /// The query text is malformed at `position`. The syntax is a
    /// comma-separated conjunction of `predicate(Arg, ...)` calls.
    #[error("query syntax error at {position}: {message}")]
    Parse {
        /// Where.
        position: Position,
        /// What was expected or found.
        message: String,
    },
    /// The query calls a predicate that does not exist with that number of
    /// arguments. See [`PREDICATES`](crate::PREDICATES) for the list.
    #[error("unknown predicate {name}/{arity} at {position}; known: {known}")]
    UnknownPredicate {
        /// The predicate's name.
        name: String,
        /// Its number of arguments.
        arity: usize,
        /// Where it is called.
        position: Position,
        /// The known predicates, `name/arity`, comma-separated.
        known: String,
    },
}
