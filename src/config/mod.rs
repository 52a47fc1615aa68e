//! Input files: study, scene, targets (TOML) and model files (JSON).
//!
//! Every file is parsed with serde into a raw type that rejects unknown keys,
//! then validated into the type the rest of the program uses. Errors name the
//! file, the line and column, the key, and say what is accepted.

pub mod error;
pub mod scene;
pub mod study;
pub mod targets;

pub use study::Study;
pub use targets::Targets;

pub use error::ConfigError;

use serde::de::DeserializeOwned;
use std::path::Path;

/// Read and deserialize a TOML file; syntax and type errors carry the file,
/// line, column and the offending key.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = read_text(path)?;
    parse_toml(path, &text)
}

/// The file's text. Bytes that are not UTF-8 are refused with the line and
/// column of the first one.
pub fn read_text(path: &Path) -> Result<String, ConfigError> {
    let bytes = std::fs::read(path).map_err(|e| ConfigError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..at]);
        let (line, column) = error::line_column(&text, at);
        ConfigError::Syntax {
            path: path.to_path_buf(),
            line,
            column,
            message: format!("byte 0x{:02X} is not UTF-8 text; save the file as UTF-8", e.as_bytes()[at]),
        }
    })
}

/// Deserialize TOML text that came from `path` (used for error messages).
pub fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::from_toml(path, text, &e))
}

/// Read and deserialize a JSON file, with line and column on error; an
/// empty file is named as such rather than as a parser's "EOF".
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = read_text(path)?;
    if text.trim().is_empty() {
        return Err(ConfigError::Syntax { path: path.to_path_buf(), line: 1, column: 1, message: "the file is empty; expected a JSON document".into() });
    }
    serde_json::from_str(&text).map_err(|e| ConfigError::Syntax {
        path: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })
}
