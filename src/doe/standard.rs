//! Minimum-aberration generators for 3–8 factors in 4–32 runs.
//!
//! The generators are the textbook ones (e.g. Montgomery, *Design and
//! Analysis of Experiments*, table of selected 2^(k−p) designs), in letter
//! syntax with the first k−p factors as base factors. The test module checks
//! by exhaustive search that each entry's word-length pattern is the minimum
//! over all generator sets of its size, so the table cannot silently hold a
//! worse design.

/// `(factors, runs, generators)`.
const TABLE: &[(usize, usize, &[&str])] = &[
    (3, 4, &["C=AB"]),
    (4, 8, &["D=ABC"]),
    (5, 8, &["D=AB", "E=AC"]),
    (5, 16, &["E=ABCD"]),
    (6, 8, &["D=AB", "E=AC", "F=BC"]),
    (6, 16, &["E=ABC", "F=BCD"]),
    (6, 32, &["F=ABCDE"]),
    (7, 8, &["D=AB", "E=AC", "F=BC", "G=ABC"]),
    (7, 16, &["E=ABC", "F=BCD", "G=ACD"]),
    (7, 32, &["F=ABCD", "G=ABDE"]),
    (8, 16, &["E=BCD", "F=ACD", "G=ABC", "H=ABD"]),
    (8, 32, &["F=ABC", "G=ABD", "H=BCDE"]),
];

/// Minimum-aberration generators for `k` factors in `runs` runs, if tabulated.
pub fn generators(k: usize, runs: usize) -> Option<&'static [&'static str]> {
    TABLE.iter().find(|(f, r, _)| *f == k && *r == runs).map(|(_, _, g)| *g)
}

/// The tabulated (factors, runs) pairs, for error messages.
pub fn available() -> String {
    TABLE.iter().map(|(k, r, _)| format!("{k} factors/{r} runs")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::{Design, Factor, Word};

    fn factors(k: usize) -> Vec<Factor> {
        (0..k).map(|i| Factor::new(format!("x{i}"), 0.0, 1.0).unwrap()).collect()
    }

    /// Smallest word-length pattern over every set of p distinct base words
    /// of length ≥ 2 (exhaustive: at most C(26, 3) sets here).
    fn best_pattern(k: usize, runs: usize) -> Vec<usize> {
        let base = runs.trailing_zeros() as usize;
        let p = k - base;
        let words: Vec<u64> = (1u64..(1 << base)).filter(|w| w.count_ones() >= 2).collect();
        let mut best: Option<Vec<usize>> = None;
        let mut idx: Vec<usize> = (0..p).collect();
        loop {
            let mut d = Design { factors: factors(k), generators: Vec::new(), center_points: 0, replicates: 1, seed: 1, foldover: None, axial: None, seeds: crate::doe::design::SeedScheme::PerReplicate };
            d.generators = idx.iter().enumerate().map(|(j, &w)| (base + j, Word(words[w]))).collect();
            let wlp = d.word_length_pattern();
            if best.as_ref().is_none_or(|b| wlp < *b) {
                best = Some(wlp);
            }
            // next combination
            let mut i = p;
            loop {
                if i == 0 {
                    return best.unwrap();
                }
                i -= 1;
                if idx[i] < words.len() - p + i {
                    idx[i] += 1;
                    for j in i + 1..p {
                        idx[j] = idx[j - 1] + 1;
                    }
                    break;
                }
            }
        }
    }

    #[test]
    fn every_table_entry_has_minimum_aberration() {
        for &(k, runs, g) in TABLE {
            let gens: Vec<String> = g.iter().map(|s| s.to_string()).collect();
            let d = Design::new(factors(k), &gens, 0).unwrap();
            assert_eq!(d.factorial_runs(), runs);
            assert_eq!(d.word_length_pattern(), best_pattern(k, runs), "{k} factors in {runs} runs");
        }
    }

    #[test]
    fn known_resolutions() {
        let res = |k, r| Design::with_runs(factors(k), r, 0).unwrap().resolution();
        assert_eq!(res(5, 16), Some(5));
        assert_eq!(res(6, 16), Some(4));
        assert_eq!(res(6, 32), Some(6));
        assert_eq!(res(7, 16), Some(4));
        assert_eq!(res(8, 16), Some(4));
        assert_eq!(res(5, 8), Some(3));
        assert_eq!(res(7, 8), Some(3));
    }
}
