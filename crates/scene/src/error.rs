//! Errors in user input, reported at the boundary with the file and the line or key.
//!
//! Everything that reads user input (scene files, meshes, images, command-line values)
//! returns an [`InputError`]. Its `Display` form is the message a user sees:
//! `path:line: message`, `path: key 'render.width': message`, or just `message`.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in an input the problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line number in a text file.
    Line(usize),
    /// A key path such as `light[2].angle` or a command-line flag such as `--width`.
    Key(String),
}

/// A problem with user input: a malformed or missing file, a value out of range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// The file the problem is in, if it came from a file.
    pub path: Option<PathBuf>,
    /// The line or key, where known.
    pub location: Option<Location>,
    /// What is wrong, in words.
    pub message: String,
}

impl InputError {
    /// An error with a message only.
    pub fn new(message: impl Into<String>) -> Self {
        InputError { path: None, location: None, message: message.into() }
    }

    /// An error in `path`.
    pub fn in_file(path: &Path, message: impl Into<String>) -> Self {
        InputError { path: Some(path.to_path_buf()), location: None, message: message.into() }
    }

    /// An error at a 1-based `line` of `path`.
    pub fn at_line(path: &Path, line: usize, message: impl Into<String>) -> Self {
        InputError {
            path: Some(path.to_path_buf()),
            location: Some(Location::Line(line)),
            message: message.into(),
        }
    }

    /// An error about a key (or flag) `key`, in no file.
    pub fn at_key(key: impl Into<String>, message: impl Into<String>) -> Self {
        InputError { path: None, location: Some(Location::Key(key.into())), message: message.into() }
    }

    /// Attaches a file, keeping any location.
    pub fn with_path(mut self, path: &Path) -> Self {
        self.path = Some(path.to_path_buf());
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.path, &self.location) {
            (Some(p), Some(Location::Line(l))) => write!(f, "{}:{}: {}", p.display(), l, self.message),
            (Some(p), Some(Location::Key(k))) => write!(f, "{}: '{}': {}", p.display(), k, self.message),
            (Some(p), None) => write!(f, "{}: {}", p.display(), self.message),
            (None, Some(Location::Key(k))) => write!(f, "'{}': {}", k, self.message),
            (None, Some(Location::Line(l))) => write!(f, "line {}: {}", l, self.message),
            (None, None) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for InputError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_file_and_line_or_key() {
        let e = InputError::at_line(Path::new("a.obj"), 7, "bad face");
        assert_eq!(e.to_string(), "a.obj:7: bad face");
        let e = InputError::at_key("--width", "must be at least 1");
        assert_eq!(e.to_string(), "'--width': must be at least 1");
    }
}
