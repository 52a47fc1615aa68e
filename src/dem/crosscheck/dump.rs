//! Reader of the LIGGGHTS `dump custom` the crosscheck decks write
//! (`id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz`, sorted by id).

use std::path::Path;

use super::CrosscheckError;
use crate::dem::Vec3;
use crate::parse::{ParseError, parse_dump};

/// State of one particle at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AtomState {
    pub x: Vec3,
    pub v: Vec3,
    pub f: Vec3,
    pub omega: Vec3,
    pub torque: Vec3,
}

/// All particles at one step, in id order.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub atoms: Vec<AtomState>,
}

const COLUMNS: [&str; 16] =
    ["id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz"];

/// Read a dump file.
pub fn read(path: &Path) -> Result<Vec<Frame>, CrosscheckError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CrosscheckError::Dump { path: path.to_path_buf(), line: 0, message: format!("cannot read: {e}") })?;
    parse(&text).map_err(|(line, message)| CrosscheckError::Dump { path: path.to_path_buf(), line, message })
}

/// Frames of dump text ([`crate::parse::parse_dump`]), checked for the
/// crosscheck's columns and id order; errors carry the 1-based line.
pub fn parse(text: &str) -> Result<Vec<Frame>, (usize, String)> {
    let dump = parse_dump(text).map_err(|e| match e {
        ParseError::Syntax { line, message, .. } => (line, message),
        other => (0, other.to_string()),
    })?;
    if dump.truncated {
        return Err((text.lines().count(), "dump ends inside a frame".into()));
    }
    dump.snapshots
        .iter()
        .map(|snap| {
            let t = &snap.atoms;
            if t.columns() != COLUMNS {
                return Err((snap.line, format!("expected columns {}", COLUMNS.join(" "))));
            }
            (0..t.len())
                .map(|a| {
                    let v = t.row(a).expect("row within the table");
                    if v[0] as usize != a + 1 {
                        let line = t.source_line(a).unwrap_or(snap.line);
                        return Err((line, "atoms must be sorted by id 1..N (dump_modify sort id)".to_string()));
                    }
                    let v3 = |i: usize| Vec3::new(v[i], v[i + 1], v[i + 2]);
                    Ok(AtomState { x: v3(1), v: v3(4), f: v3(7), omega: v3(10), torque: v3(13) })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|atoms| Frame { step: snap.timestep, atoms })
        })
        .collect()
}

/// `frames` as dump text in the crosscheck's columns, every value in
/// shortest round-trip form (the native run beside LIGGGHTS' dump, for a
/// reader or a diff): [`parse`] reads it back bit for bit.
pub fn format(frames: &[Frame]) -> String {
    use std::fmt::Write;
    let mut text = String::new();
    for frame in frames {
        let _ = write!(text, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n0 0\n0 0\n0 0\n", frame.step, frame.atoms.len());
        let _ = writeln!(text, "ITEM: ATOMS {} ", COLUMNS.join(" "));
        for (k, a) in frame.atoms.iter().enumerate() {
            let _ = write!(text, "{}", k + 1);
            for v in [a.x, a.v, a.f, a.omega, a.torque] {
                let _ = write!(text, " {:e} {:e} {:e}", v.x, v.y, v.z);
            }
            text.push('\n');
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formatted_frames_read_back_bit_for_bit() {
        let mut frames = parse(ONE).unwrap();
        frames[0].atoms[0].f.x = 1.0 / 3.0;
        frames.push(Frame { step: 8, atoms: vec![AtomState { v: Vec3::new(-2.5e-17, 0.0, 6.02e23), ..frames[0].atoms[0] }] });
        assert_eq!(parse(&format(&frames)).unwrap(), frames);
    }

    const ONE: &str = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\n\
ITEM: ATOMS id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz \n\
1 1 2 3 4 5 6 7 8 9 10 11 12 13 14 1.5e-3\n";

    #[test]
    fn reads_a_frame() {
        let f = parse(ONE).unwrap();
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].step, 7);
        assert_eq!(f[0].atoms[0].f, Vec3::new(7.0, 8.0, 9.0));
        assert_eq!(f[0].atoms[0].torque.z, 1.5e-3);
    }

    #[test]
    fn a_short_line_is_reported_with_its_line_number() {
        let bad = ONE.replace(" 1.5e-3", "");
        let (line, msg) = parse(&bad).unwrap_err();
        assert_eq!(line, 10);
        assert!(msg.contains("expected 16 values"), "{msg}");
    }
}
