//! A factor: a named parameter varied between a low and a high level.

use serde::{Deserialize, Serialize};

/// A design factor with its physical range. `low < high` is guaranteed by
/// [`Factor::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Factor {
    pub name: String,
    pub low: f64,
    pub high: f64,
}

impl Factor {
    /// A factor; `None` unless both levels are finite and `low < high`.
    pub fn new(name: impl Into<String>, low: f64, high: f64) -> Option<Factor> {
        (low.is_finite() && high.is_finite() && low < high).then(|| Factor {
            name: name.into(),
            low,
            high,
        })
    }

    /// Centre `c = (high + low)/2`, physical units (halves first: no overflow).
    pub fn center(&self) -> f64 {
        0.5 * self.high + 0.5 * self.low
    }

    /// Half-range `h = (high − low)/2`, physical units.
    pub fn half_range(&self) -> f64 {
        0.5 * self.high - 0.5 * self.low
    }

    /// Coded value `x = (v − c)/h`.
    pub fn coded(&self, physical: f64) -> f64 {
        (physical - self.center()) / self.half_range()
    }

    /// Physical value `v = c + h·x` (exactly `low`/`high` at x = ∓1).
    pub fn physical(&self, coded: f64) -> f64 {
        if coded == -1.0 {
            self.low
        } else if coded == 1.0 {
            self.high
        } else {
            self.center() + self.half_range() * coded
        }
    }
}

impl std::str::FromStr for Factor {
    type Err = String;

    /// `NAME=LOW:HIGH` (the `--factor` and `--bound` syntax).
    fn from_str(s: &str) -> Result<Factor, String> {
        let (name, lo, hi) = parse_range(s)?;
        Factor::new(name, lo, hi).ok_or_else(|| format!("`{s}`: LOW must be below HIGH"))
    }
}

/// Column names a factor may not take (they are results.csv/design columns).
const RESERVED: &[&str] = &["run", "center", "status", "replicate", "seed", "folded", "axial", "wall_time_s", "particles", "max_overlap_d", "message", "1"];

/// Check a factor name: non-empty, no white space or `* , = : "`, not a
/// reserved column or response key, not ending in `_coded`.
pub fn check_name(name: &str) -> Result<(), String> {
    let accepted = "a factor name is letters, digits, `_`, `-` or `.`, e.g. young_pa";
    if name.is_empty() {
        return Err(format!("empty factor name; {accepted}"));
    }
    if let Some(c) = name.chars().find(|c| c.is_whitespace() || "*,=:\"'".contains(*c)) {
        return Err(format!("factor name `{name}` contains `{c}`; {accepted}"));
    }
    if RESERVED.contains(&name) || crate::responses::ResponseKey::parse(name).is_some() || name.ends_with("_coded") {
        return Err(format!("`{name}` is reserved for a results column; choose another factor name"));
    }
    Ok(())
}

/// Parse `NAME=LOW:HIGH` (the `--factor` and `--bound` syntax).
pub fn parse_range(arg: &str) -> Result<(String, f64, f64), String> {
    let accepted = "expected NAME=LOW:HIGH with numbers LOW < HIGH, e.g. Young=20e6:30e6";
    let (name, range) = arg
        .split_once('=')
        .ok_or_else(|| format!("`{arg}`: {accepted}"))?;
    let (lo, hi) = range
        .split_once(':')
        .ok_or_else(|| format!("`{arg}`: {accepted}"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("`{arg}`: empty name; {accepted}"));
    }
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{arg}`: `{s}` is not a number; {accepted}"))
    };
    let (lo, hi) = (num(lo)?, num(hi)?);
    if lo >= hi {
        return Err(format!("`{arg}`: LOW must be below HIGH; {accepted}"));
    }
    Ok((name.to_string(), lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coding_maps_levels_to_minus_one_zero_plus_one() {
        let f = Factor::new("Young", 20e6, 30e6).unwrap();
        assert_eq!(f.coded(20e6), -1.0);
        assert_eq!(f.coded(25e6), 0.0);
        assert_eq!(f.coded(30e6), 1.0);
        assert_eq!(f.physical(0.5), 27.5e6);
    }

    #[test]
    fn names_are_checked_and_huge_ranges_do_not_overflow() {
        assert!(check_name("young_pa").is_ok());
        assert!(check_name("a*b").unwrap_err().contains("contains `*`"));
        assert!(check_name("status").unwrap_err().contains("reserved"));
        assert!(check_name("compressibility").unwrap_err().contains("reserved"));
        let f = Factor::new("x", -1e308, 1.7e308).unwrap();
        assert!(f.center().is_finite() && f.physical(0.0).is_finite());
    }

    #[test]
    fn range_syntax_is_checked() {
        assert_eq!(parse_range("mu=0.1:0.15").unwrap(), ("mu".into(), 0.1, 0.15));
        assert!(parse_range("mu=0.15:0.1").unwrap_err().contains("LOW must be below HIGH"));
        assert!(parse_range("mu").unwrap_err().contains("NAME=LOW:HIGH"));
        assert!(parse_range("mu=a:1").unwrap_err().contains("`a` is not a number"));
        assert!(Factor::new("x", 1.0, 1.0).is_none());
    }
}
