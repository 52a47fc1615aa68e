//! Parsers for LIGGGHTS output (nom 8): the log/screen text with its thermo
//! blocks ([`log`](mod@log)), `fix print` files ([`print`](mod@print)) and `dump custom` files
//! ([`dump`]).
//!
//! Every parser takes the whole text (`&str`; use [`read_text`] for a file,
//! which also tolerates the stray non-UTF-8 bytes LIGGGHTS sometimes writes
//! after an `MPI_Abort`) and returns either a typed value or a
//! [`ParseError`] with the 1-based line and column of the problem. Parsers
//! never panic on any input (a proptest checks this).
//!
//! Numbers are parsed with [`number::number`], which accepts everything
//! LIGGGHTS prints for a double, including `nan`, `-nan`, `inf` and `-inf`;
//! non-finite values are kept in the tables and listed by
//! [`Table::non_finite`], never silently dropped.
//!
//! Tables ([`Table`]) are column-major with lookup by name; a missing column
//! is an error that lists the available ones.

pub mod dump;
pub mod error;
pub mod log;
pub mod number;
pub mod print;
pub mod table;

mod lines;

pub use dump::{BoxBounds, DumpFile, DumpSnapshot, parse_dump, parse_dump_file};
pub use error::ParseError;
pub use log::{
    LiggghtsError, LiggghtsLog, LiggghtsVersion, LogMessage, LoopTime, LostAtoms, Marker, ThermoRun, Throughput,
    locate_command, markers, parse_log, parse_log_file,
};
pub use print::{PrintFile, parse_print, parse_print_file};
pub use table::{NonFinite, Table};

use std::path::Path;

/// Read a LIGGGHTS output file as text. Invalid UTF-8 (LIGGGHTS can leave
/// garbage bytes on the screen when MPI aborts) is replaced by U+FFFD
/// instead of failing.
pub fn read_text(path: &Path) -> Result<String, ParseError> {
    let bytes = std::fs::read(path).map_err(|source| ParseError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
