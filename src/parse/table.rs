//! A column-major numeric table with lookup by column name.

use super::ParseError;

/// A table of numbers parsed from LIGGGHTS output: named columns, one row
/// per data line, each row remembering the source line it came from.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Table {
    /// What the table is (e.g. `thermo run 2`, `fix print file`), used in
    /// error messages.
    name: String,
    columns: Vec<String>,
    data: Vec<Vec<f64>>,
    source_lines: Vec<usize>,
}

/// One non-finite value (`nan`, `inf`) found in a table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NonFinite {
    /// 1-based source line.
    pub line: usize,
    /// 0-based row in the table.
    pub row: usize,
    /// Column name.
    pub column: String,
    /// The value (NaN or ±∞).
    pub value: f64,
}

impl Table {
    /// An empty table with these column names.
    pub fn new(name: impl Into<String>, columns: Vec<String>) -> Table {
        let n = columns.len();
        Table {
            name: name.into(),
            columns,
            data: vec![Vec::new(); n],
            source_lines: Vec::new(),
        }
    }

    /// Append one row (must have one value per column; extra values are
    /// ignored, missing ones are not possible through the parsers).
    pub(crate) fn push_row(&mut self, values: &[f64], line: usize) {
        for (col, v) in self.data.iter_mut().zip(values) {
            col.push(*v);
        }
        self.source_lines.push(line);
    }

    /// What the table is, as used in messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The column names, in file order, as printed.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.source_lines.len()
    }

    /// No rows?
    pub fn is_empty(&self) -> bool {
        self.source_lines.is_empty()
    }

    /// Index of a column by exact name.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Is there a column of that name?
    pub fn has_column(&self, name: &str) -> bool {
        self.column_index(name).is_some()
    }

    /// The values of a column by name; the error lists the available columns.
    pub fn column(&self, name: &str) -> Result<&[f64], ParseError> {
        match self.column_index(name) {
            Some(i) => Ok(&self.data[i]),
            None => Err(ParseError::MissingColumn {
                table: self.name.clone(),
                name: name.to_string(),
                available: if self.columns.is_empty() {
                    "(none)".to_string()
                } else {
                    self.columns.join(", ")
                },
            }),
        }
    }

    /// Row `i` as a vector (one value per column).
    pub fn row(&self, i: usize) -> Option<Vec<f64>> {
        if i >= self.len() {
            return None;
        }
        Some(self.data.iter().map(|c| c[i]).collect())
    }

    /// 1-based source line of row `i`.
    pub fn source_line(&self, i: usize) -> Option<usize> {
        self.source_lines.get(i).copied()
    }

    /// Every NaN or infinite value, in row order.
    pub fn non_finite(&self) -> Vec<NonFinite> {
        let mut out = Vec::new();
        for row in 0..self.len() {
            for (c, col) in self.data.iter().enumerate() {
                let v = col[row];
                if !v.is_finite() {
                    out.push(NonFinite {
                        line: self.source_lines[row],
                        row,
                        column: self.columns[c].clone(),
                        value: v,
                    });
                }
            }
        }
        out
    }

    /// The rows `keep` selects, as a new table (same columns and source lines).
    fn select(&self, keep: &[bool], name: String) -> Table {
        let mut t = Table::new(name, self.columns.clone());
        for (row, k) in keep.iter().enumerate() {
            if *k {
                t.data
                    .iter_mut()
                    .zip(&self.data)
                    .for_each(|(dst, src)| dst.push(src[row]));
                t.source_lines.push(self.source_lines[row]);
            }
        }
        t
    }

    /// Rows `range` as a new table.
    fn slice(&self, range: std::ops::Range<usize>, name: String) -> Table {
        Table {
            name,
            columns: self.columns.clone(),
            data: self.data.iter().map(|c| c[range.clone()].to_vec()).collect(),
            source_lines: self.source_lines[range].to_vec(),
        }
    }

    /// The rows where `pred(value of column name)` holds, as a new table.
    pub fn rows_where(&self, name: &str, pred: impl Fn(f64) -> bool) -> Result<Table, ParseError> {
        let keep: Vec<bool> = self.column(name)?.iter().map(|v| pred(*v)).collect();
        Ok(self.select(&keep, format!("{} ({name} selected)", self.name)))
    }

    /// Maximal runs of consecutive rows where `pred(value of column name)`
    /// holds, each as its own table, in order (e.g. the measurement windows
    /// flagged `phase = 1` in a `fix print` file).
    pub fn segments_where(&self, name: &str, pred: impl Fn(f64) -> bool) -> Result<Vec<Table>, ParseError> {
        let flags: Vec<bool> = self.column(name)?.iter().map(|v| pred(*v)).collect();
        let mut out = Vec::new();
        let mut start = None;
        for i in 0..=flags.len() {
            let on = flags.get(i).copied().unwrap_or(false);
            match (on, start) {
                (true, None) => start = Some(i),
                (false, Some(a)) => {
                    out.push(self.slice(a..i, format!("{} segment {}", self.name, out.len() + 1)));
                    start = None;
                }
                _ => {}
            }
        }
        Ok(out)
    }

    /// The columns as `(name, values)` pairs, e.g. to build an engine-
    /// independent stage series.
    pub fn into_columns(self) -> Vec<(String, Vec<f64>)> {
        self.columns.into_iter().zip(self.data).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_column_lists_the_available_ones() {
        let mut t = Table::new("fix print file", vec!["step".into(), "time".into()]);
        t.push_row(&[1.0, 0.5], 2);
        assert_eq!(t.column("time").unwrap(), &[0.5]);
        let e = t.column("tau").unwrap_err().to_string();
        assert!(e.contains("`tau`") && e.contains("step, time"), "{e}");
    }

    #[test]
    fn segments_follow_a_flag_column() {
        let mut t = Table::new("p", vec!["step".into(), "phase".into()]);
        for (i, ph) in [0.0, 1.0, 1.0, 0.0, 0.0, 1.0].iter().enumerate() {
            t.push_row(&[i as f64, *ph], i + 2);
        }
        let segs = t.segments_where("phase", |p| p == 1.0).unwrap();
        assert_eq!(segs.len(), 2);
        assert_eq!(segs[0].column("step").unwrap(), &[1.0, 2.0]);
        assert_eq!(segs[1].column("step").unwrap(), &[5.0]);
        assert_eq!(segs[1].source_line(0), Some(7));
        assert_eq!(t.rows_where("phase", |p| p == 0.0).unwrap().len(), 3);
        assert!(t.segments_where("nope", |_| true).is_err());
    }
}
