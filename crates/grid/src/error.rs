//! Errors of the grid crate.

/// Everything that can go wrong while building a navigability grid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// Arrays given by the caller do not match the grid's shape.
    #[error("{message}")]
    Shape {
        /// What did not match.
        message: String,
    },
    /// A limit was exceeded (cells, memory, reasons).
    #[error("{what} is more than this grid can hold")]
    TooLarge {
        /// What was too large.
        what: String,
    },
}
