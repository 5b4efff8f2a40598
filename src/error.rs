//! The library's error type: every variant names the input that failed and what is wrong.

use std::path::PathBuf;

/// Everything that can go wrong in the library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file or folder could not be read or written.
    #[error("cannot access {}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// An input file's content cannot be used; `line` is 1-based where the problem has one.
    #[error("{}{}: {problem}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Input {
        /// The file.
        path: PathBuf,
        /// The 1-based line of the problem, for text formats.
        line: Option<usize>,
        /// What is wrong, in words a user can act on.
        problem: String,
    },
    /// Two outline files share a stem, so the shape's name would be ambiguous.
    #[error("two shape files named {name:?}: {} and {}; rename one", first.display(), second.display())]
    DuplicateName {
        /// The shared stem.
        name: String,
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
    },
    /// Two shapes carry anchors (`AlignOptions::anchors`) in different cyclic orders along
    /// their outlines, so no warping path passes through them all.
    #[error("{} and {}: {problem}", first.display(), second.display())]
    Anchors {
        /// The first shape's file (its name, for a shape made in memory).
        first: PathBuf,
        /// The second shape's file.
        second: PathBuf,
        /// Which anchors, and what to do.
        problem: String,
    },
    /// The consistency optimization needs triangles, so at least three shapes.
    #[error(
        "{}: found {}, need at least 3 (the consistency LP works on triangles){}",
        folder.display(),
        count(*found, "shape"),
        unread(*unread_subfolders)
    )]
    TooFewShapes {
        /// The collection folder.
        folder: PathBuf,
        /// How many shapes were read.
        found: usize,
        /// How many subfolders were not read (see `LoadOptions::recursive`).
        unread_subfolders: usize,
    },
    /// An option value is out of its valid range.
    #[error("invalid {option}: {reason}")]
    InvalidOption {
        /// The option, as the library names it: the options struct and its field (e.g.
        /// `AlignOptions::points`).
        option: &'static str,
        /// Why the value is rejected.
        reason: String,
    },
    /// An output folder cannot be written without risking files contourmaps did not write.
    #[error("output folder {}: {problem}", path.display())]
    Output {
        /// The output folder.
        path: PathBuf,
        /// What is wrong, and what to do.
        problem: String,
    },
    /// Maps given to the optimizer do not fit the shapes they claim to connect.
    #[error("inconsistent maps: {0}")]
    InvalidMaps(String),
    /// The caller's [`crate::Progress::cancelled`] asked the work to stop before it finished.
    #[error("cancelled before the work finished")]
    Cancelled,
    /// The LP solver failed, which for Problem 2 (always feasible, bounded below) means a
    /// numerical breakdown of the backend.
    #[error("consistency LP failed: {0}")]
    Lp(String),
}

impl Error {
    /// The message with every underlying cause, as `cause: cause: …` on one line.
    pub fn full_message(&self) -> String {
        let mut text = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(cause) = source {
            text.push_str(&format!(": {cause}"));
            source = cause.source();
        }
        text
    }

    /// An [`Error::Input`] for `path` with no line.
    pub fn input(path: impl Into<PathBuf>, problem: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            line: None,
            problem: problem.into(),
        }
    }

    /// An [`Error::Input`] for line `line` (1-based) of `path`.
    pub fn input_at(path: impl Into<PathBuf>, line: usize, problem: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            line: Some(line),
            problem: problem.into(),
        }
    }

    /// An [`Error::Output`] for the output folder `path`.
    pub fn output(path: impl Into<PathBuf>, problem: impl Into<String>) -> Self {
        Error::Output {
            path: path.into(),
            problem: problem.into(),
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// "1 shape", "2 shapes": a count with its noun, singular or plural.
pub(crate) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn unread(subfolders: usize) -> String {
    match subfolders {
        0 => String::new(),
        n => format!(
            "; {} not read: add LoadOptions::recursive to read them",
            count(n, "subfolder")
        ),
    }
}

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
