//! The error type of the LIGGGHTS output parsers.

use std::path::{Path, PathBuf};

/// What was wrong with a LIGGGHTS output file, and where.
#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The text does not have the expected shape. `line` and `column` are
    /// 1-based (column counts characters); `message` says what was expected.
    #[error("{}{line}:{column}: {message}", prefix(path))]
    Syntax {
        path: Option<PathBuf>,
        line: usize,
        column: usize,
        message: String,
    },
    /// A column was asked for by name and is not in the table.
    #[error("no column `{name}` in {table}; available columns: {available}")]
    MissingColumn {
        table: String,
        name: String,
        available: String,
    },
}

fn prefix(path: &Option<PathBuf>) -> String {
    match path {
        Some(p) => format!("{}:", p.display()),
        None => "line ".to_string(),
    }
}

impl ParseError {
    /// A syntax error at `line`, `column` (1-based).
    pub fn syntax(line: usize, column: usize, message: impl Into<String>) -> ParseError {
        ParseError::Syntax {
            path: None,
            line,
            column,
            message: message.into(),
        }
    }

    /// Attach the file a syntax error came from (other variants unchanged).
    pub fn with_path(self, file: &Path) -> ParseError {
        match self {
            ParseError::Syntax {
                line, column, message, ..
            } => ParseError::Syntax {
                path: Some(file.to_path_buf()),
                line,
                column,
                message,
            },
            other => other,
        }
    }

    /// `(line, column)` of a syntax error.
    pub fn location(&self) -> Option<(usize, usize)> {
        match self {
            ParseError::Syntax { line, column, .. } => Some((*line, *column)),
            _ => None,
        }
    }
}
