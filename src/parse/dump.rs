//! `dump custom` files: repeated snapshots of
//! `ITEM: TIMESTEP` / `ITEM: NUMBER OF ATOMS` / `ITEM: BOX BOUNDS …` /
//! `ITEM: ATOMS id type x y z …`.

use super::lines::{Line, fields, lines};
use super::log::data_row;
use super::number::parse_unsigned;
use super::table::Table;
use super::{ParseError, read_text};
use nom::bytes::complete::tag;
use nom::character::complete::space0;
use nom::combinator::rest;
use nom::{IResult, Parser};
use std::path::Path;

/// A parsed dump file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DumpFile {
    /// Complete snapshots, in file order.
    pub snapshots: Vec<DumpSnapshot>,
    /// The file ended inside a snapshot (run killed while dumping); that
    /// partial snapshot is not in `snapshots`.
    pub truncated: bool,
}

/// One snapshot.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DumpSnapshot {
    /// 1-based line of its `ITEM: TIMESTEP`.
    pub line: usize,
    pub timestep: u64,
    pub box_bounds: BoxBounds,
    /// One row per atom, columns as named on the `ITEM: ATOMS` line.
    pub atoms: Table,
}

/// `ITEM: BOX BOUNDS` with its boundary flags (e.g. `ff ff ff`), bounds
/// and, for triclinic boxes (`xy xz yz` flags), the tilt factors.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BoxBounds {
    pub flags: Vec<String>,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub tilt: Option<[f64; 3]>,
}

struct Cursor<'a> {
    lines: Vec<Line<'a>>,
    pos: usize,
}

enum Step<T> {
    Ok(T),
    /// End of input inside a snapshot.
    Eof,
}

impl<'a> Cursor<'a> {
    fn next(&mut self) -> Option<Line<'a>> {
        let l = self.lines.get(self.pos).copied();
        self.pos += 1;
        l
    }
}

fn item<'a>(name: &'static str) -> impl Parser<&'a str, Output = &'a str, Error = nom::error::Error<&'a str>> {
    (tag("ITEM:"), space0, tag(name), rest).map(|(_, _, _, r): (_, _, _, &str)| r)
}

fn expect_item<'a>(c: &mut Cursor<'a>, name: &'static str) -> Result<Step<(Line<'a>, &'a str)>, ParseError> {
    let Some(line) = c.next() else {
        return Ok(Step::Eof);
    };
    let parsed: IResult<&str, &str> = item(name).parse(line.text.trim());
    match parsed {
        Ok((_, r)) => Ok(Step::Ok((line, r))),
        Err(_) => Err(ParseError::syntax(
            line.number,
            1,
            format!("expected `ITEM: {name}`, found `{}`", line.text.trim()),
        )),
    }
}

fn expect_unsigned(c: &mut Cursor<'_>, what: &str) -> Result<Step<u64>, ParseError> {
    let Some(line) = c.next() else {
        return Ok(Step::Eof);
    };
    let fs = fields(line.text);
    match fs.as_slice() {
        [f] => parse_unsigned(f.text).map(Step::Ok).ok_or_else(|| {
            ParseError::syntax(
                line.number,
                f.column,
                format!("expected {what} (an unsigned integer), found `{}`", f.text),
            )
        }),
        _ => Err(ParseError::syntax(
            line.number,
            fs.get(1).map_or(1, |f| f.column),
            format!("expected {what} alone on the line"),
        )),
    }
}

fn snapshot(c: &mut Cursor<'_>) -> Result<Step<DumpSnapshot>, ParseError> {
    let Step::Ok((first, _)) = expect_item(c, "TIMESTEP")? else {
        return Ok(Step::Eof);
    };
    let Step::Ok(timestep) = expect_unsigned(c, "the timestep")? else {
        return Ok(Step::Eof);
    };
    let Step::Ok(_) = expect_item(c, "NUMBER OF ATOMS")? else {
        return Ok(Step::Eof);
    };
    let Step::Ok(natoms) = expect_unsigned(c, "the number of atoms")? else {
        return Ok(Step::Eof);
    };
    let Step::Ok((_, flags)) = expect_item(c, "BOX BOUNDS")? else {
        return Ok(Step::Eof);
    };
    let flags: Vec<String> = flags.split_whitespace().map(str::to_string).collect();
    let triclinic = flags.iter().any(|f| f == "xy");
    let ncols = if triclinic { 3 } else { 2 };
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    let mut tilt = [0.0; 3];
    for k in 0..3 {
        let Some(line) = c.next() else {
            return Ok(Step::Eof);
        };
        let v = data_row(&line, ncols)?;
        lo[k] = v[0];
        hi[k] = v[1];
        if triclinic {
            tilt[k] = v[2];
        }
    }
    let Step::Ok((atoms_line, cols)) = expect_item(c, "ATOMS")? else {
        return Ok(Step::Eof);
    };
    let columns: Vec<String> = cols.split_whitespace().map(str::to_string).collect();
    if columns.is_empty() {
        return Err(ParseError::syntax(
            atoms_line.number,
            atoms_line.text.chars().count() + 1,
            "`ITEM: ATOMS` names no columns; expected e.g. `ITEM: ATOMS id type x y z`",
        ));
    }
    let mut atoms = Table::new(format!("dump snapshot at timestep {timestep}"), columns);
    for _ in 0..natoms {
        let Some(line) = c.next() else {
            return Ok(Step::Eof);
        };
        let v = data_row(&line, atoms.columns().len())?;
        atoms.push_row(&v, line.number);
    }
    Ok(Step::Ok(DumpSnapshot {
        line: first.number,
        timestep,
        box_bounds: BoxBounds {
            flags,
            lo,
            hi,
            tilt: triclinic.then_some(tilt),
        },
        atoms,
    }))
}

/// Parse a dump custom file. Blank lines between snapshots are allowed; a
/// file that ends inside a snapshot is flagged [`DumpFile::truncated`].
pub fn parse_dump(text: &str) -> Result<DumpFile, ParseError> {
    let mut c = Cursor {
        lines: lines(text),
        pos: 0,
    };
    let mut snapshots = Vec::new();
    loop {
        while c.lines.get(c.pos).is_some_and(|l| l.text.trim().is_empty()) {
            c.pos += 1;
        }
        if c.pos >= c.lines.len() {
            return Ok(DumpFile {
                snapshots,
                truncated: false,
            });
        }
        match snapshot(&mut c)? {
            Step::Ok(s) => snapshots.push(s),
            Step::Eof => {
                return Ok(DumpFile {
                    snapshots,
                    truncated: true,
                });
            }
        }
    }
}

/// Read and parse a dump custom file.
pub fn parse_dump_file(path: &Path) -> Result<DumpFile, ParseError> {
    parse_dump(&read_text(path)?).map_err(|e| e.with_path(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE: &str = "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 2\nITEM: ATOMS id type x y z\n1 1 0.1 0.2 0.3\n2 1 0.4 0.5 0.6\n";

    #[test]
    fn snapshot_round_trip() {
        let d = parse_dump(&format!("{ONE}{}", ONE.replace("\n10\n", "\n20\n"))).unwrap();
        assert_eq!(d.snapshots.len(), 2);
        assert_eq!(d.snapshots[1].timestep, 20);
        assert_eq!(d.snapshots[0].atoms.column("z").unwrap(), &[0.3, 0.6]);
        assert_eq!(d.snapshots[0].box_bounds.hi, [1.0, 1.0, 2.0]);
        assert!(!d.truncated);
    }

    #[test]
    fn truncated_and_malformed_snapshots() {
        let cut = &ONE[..ONE.len() - 16];
        let d = parse_dump(cut).unwrap();
        assert!(d.truncated && d.snapshots.is_empty());
        let e = parse_dump(&ONE.replace("ITEM: NUMBER OF ATOMS", "ITEM: NATOMS")).unwrap_err();
        assert_eq!(e.location(), Some((3, 1)), "{e}");
        let e = parse_dump(&ONE.replace("0.5", "x")).unwrap_err();
        assert_eq!(e.location(), Some((11, 9)), "{e}");
    }
}
