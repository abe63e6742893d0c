//! Errors of writing and reading run folders. Each names the file and what
//! is wrong with it; I/O causes are kept as the error's source.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// The destination exists and is a file.
    #[error("out must be a directory, {} is a file", path.display())]
    NotADirectory { path: PathBuf },
    /// A folder could not be created.
    #[error("out must be a writable directory: cannot create {}", path.display())]
    Unwritable {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot read {}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file was read but its content is not what rodgas writes.
    #[error("{} is not a rodgas {what}: {reason}", path.display())]
    Corrupt {
        path: PathBuf,
        what: &'static str,
        reason: String,
    },
    /// summary.json lists a table this version does not know, or lacks one asked for.
    #[error("{}: {reason}", path.display())]
    Table { path: PathBuf, reason: String },
    #[error("cannot serialize {what}")]
    Serialize {
        what: &'static str,
        #[source]
        source: serde_json::Error,
    },
}
