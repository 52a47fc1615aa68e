//! Reader of the LIGGGHTS `dump custom` the crosscheck decks write
//! (`id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz`, sorted by id).

use std::path::Path;

use super::CrosscheckError;
use crate::dem::Vec3;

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

/// Parse dump text; errors carry the 1-based line number.
pub fn parse(text: &str) -> Result<Vec<Frame>, (usize, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = Vec::new();
    let mut k = 0;
    let err = |k: usize, m: &str| (k + 1, m.to_string());
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        if lines[k].trim() != "ITEM: TIMESTEP" {
            return Err(err(k, "expected `ITEM: TIMESTEP`"));
        }
        let step: u64 = lines.get(k + 1).and_then(|l| l.trim().parse().ok()).ok_or_else(|| err(k + 1, "expected a step number"))?;
        if lines.get(k + 2).map(|l| l.trim()) != Some("ITEM: NUMBER OF ATOMS") {
            return Err(err(k + 2, "expected `ITEM: NUMBER OF ATOMS`"));
        }
        let n: usize = lines.get(k + 3).and_then(|l| l.trim().parse().ok()).ok_or_else(|| err(k + 3, "expected an atom count"))?;
        // ITEM: BOX BOUNDS + 3 lines, then ITEM: ATOMS <columns>.
        let header_line = k + 8;
        let header = lines.get(header_line).ok_or_else(|| err(header_line, "expected `ITEM: ATOMS …`"))?;
        let cols: Vec<&str> = header.split_whitespace().skip(2).collect();
        if cols != COLUMNS {
            return Err(err(header_line, &format!("expected columns {}", COLUMNS.join(" "))));
        }
        let mut atoms = Vec::with_capacity(n);
        for a in 0..n {
            let l = header_line + 1 + a;
            let line = lines.get(l).ok_or_else(|| err(l, "dump ends inside a frame"))?;
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| err(l, &format!("not a number: {e}")))?;
            if v.len() != COLUMNS.len() {
                return Err(err(l, &format!("expected {} values, found {}", COLUMNS.len(), v.len())));
            }
            if v[0] as usize != a + 1 {
                return Err(err(l, "atoms must be sorted by id 1..N (dump_modify sort id)"));
            }
            let v3 = |i: usize| Vec3::new(v[i], v[i + 1], v[i + 2]);
            atoms.push(AtomState { x: v3(1), v: v3(4), f: v3(7), omega: v3(10), torque: v3(13) });
        }
        frames.push(Frame { step, atoms });
        k = header_line + 1 + n;
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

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
