//! `fix print` files as ft4cal's decks write them:
//! `fix ID all print N "<values>" file F screen no title "# step time colA …"`,
//! i.e. a `#`-prefixed title line of column names, then one line of
//! whitespace-separated numbers per print interval.

use super::lines::{fields, last_line_complete, lines};
use super::log::data_row;
use super::table::{NonFinite, Table};
use super::{ParseError, read_text};
use std::path::Path;

/// A parsed `fix print` file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PrintFile {
    /// The values, columns named by the title line.
    pub table: Table,
    /// 1-based line of the title.
    pub title_line: usize,
    /// The last line was cut mid-way (run killed while writing) and dropped.
    pub truncated: bool,
}

impl PrintFile {
    /// Column by name (error lists the available columns).
    pub fn column(&self, name: &str) -> Result<&[f64], ParseError> {
        self.table.column(name)
    }

    /// Every `nan`/`inf` value with its line and column.
    pub fn non_finite(&self) -> Vec<NonFinite> {
        self.table.non_finite()
    }
}

/// Parse a `fix print` file. The first non-blank line must be the title
/// (`# name name …`); a repeated identical title (the same fix re-created
/// on the same file with `append`) is skipped; a different title is an
/// error. A last line without its newline that does not hold a full row is
/// dropped and flagged as [`PrintFile::truncated`].
pub fn parse_print(text: &str) -> Result<PrintFile, ParseError> {
    let all = lines(text);
    let last_complete = last_line_complete(text);
    let mut table: Option<(Table, usize)> = None;
    let mut truncated = false;
    for (idx, line) in all.iter().enumerate() {
        let t = line.text.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(title) = t.strip_prefix('#') {
            let columns: Vec<String> = title.split_whitespace().map(str::to_string).collect();
            match &table {
                None => {
                    if columns.is_empty() {
                        return Err(ParseError::syntax(
                            line.number,
                            line.text.chars().count() + 1,
                            "the title line names no columns; expected `# name name …`",
                        ));
                    }
                    table = Some((Table::new("fix print file", columns), line.number));
                }
                Some((tab, _)) if tab.columns() == columns.as_slice() => {}
                Some((tab, first)) => {
                    return Err(ParseError::syntax(
                        line.number,
                        1,
                        format!(
                            "a second title with different columns ({}); the title at line {first} has: {}",
                            columns.join(" "),
                            tab.columns().join(" ")
                        ),
                    ));
                }
            }
            continue;
        }
        let Some((tab, _)) = table.as_mut() else {
            let col = fields(line.text).first().map_or(1, |f| f.column);
            return Err(ParseError::syntax(
                line.number,
                col,
                "expected the title line `# name name …` before the first values",
            ));
        };
        match data_row(line, tab.columns().len()) {
            Ok(values) => tab.push_row(&values, line.number),
            Err(_) if idx + 1 == all.len() && !last_complete => truncated = true,
            Err(e) => return Err(e),
        }
    }
    match table {
        Some((table, title_line)) => Ok(PrintFile {
            table,
            title_line,
            truncated,
        }),
        None => Err(ParseError::syntax(
            1,
            1,
            "empty fix print file: expected a title line `# name name …`",
        )),
    }
}

/// Read and parse a `fix print` file.
pub fn parse_print_file(path: &Path) -> Result<PrintFile, ParseError> {
    parse_print(&read_text(path)?).map_err(|e| e.with_path(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncated_last_line_is_flagged_not_fatal() {
        let p = parse_print("# step tau\n1 2.0\n2 3.").unwrap();
        assert_eq!(p.table.len(), 2, "`2 3.` is a complete row");
        let p = parse_print("# step tau\n1 2.0\n2").unwrap();
        assert!(p.truncated);
        assert_eq!(p.table.len(), 1);
    }

    #[test]
    fn wrong_field_count_mid_file_is_an_error() {
        let e = parse_print("# step tau\n1 2.0 5\n2 3\n").unwrap_err();
        assert_eq!(e.location(), Some((2, 7)), "{e}");
    }

    #[test]
    fn values_before_a_title_are_an_error() {
        let e = parse_print("  1 2\n").unwrap_err();
        assert_eq!(e.location(), Some((1, 3)));
        assert!(parse_print("").is_err());
        assert!(parse_print("#\n").is_err());
    }
}
