//! What can stop a portfolio from opening or a cell from loading.

use std::path::PathBuf;

/// Everything that can go wrong opening a portfolio or loading its cells.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No path was given.
    #[error(
        "no charts were given: give ENC_ROOT directories, CATALOG.031 files or base cells (.000)"
    )]
    NoPaths,
    /// A path given, or a cell in it, could not be read (the decoder's error names the file).
    #[error(transparent)]
    Chart(#[from] encroute_s57::Error),
    /// The paths hold no cell that could be indexed.
    #[error("no cell could be indexed under {}: {reason}", .path.display())]
    Empty {
        /// The first path given.
        path: PathBuf,
        /// What was found instead (the first problems met, or that no cell was found).
        reason: String,
    },
}
