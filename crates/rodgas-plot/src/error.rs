use std::path::PathBuf;

/// Everything that can go wrong in this crate.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A figure breaks a rule of the data model.
    #[error("figure {figure:?}: {message}")]
    Invalid { figure: String, message: String },
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A figure CSV does not match its metadata or is malformed.
    #[error("figure CSV {}: {message}", path.display())]
    Csv { path: PathBuf, message: String },
    /// JSON (de)serialisation failed.
    #[error("JSON {}: {source}", path.display())]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    /// plotters reported a drawing error.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
}
