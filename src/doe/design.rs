//! Full and fractional two-level factorial designs (2^(k−p)), their defining
//! relation, resolution and alias chains.
//!
//! A 2^(k−p) design has k−p *base* factors that run through every ±1
//! combination in standard (Yates) order — the first base factor alternates
//! fastest — and p *generated* factors whose columns are products of base
//! columns, `E = ABCD`. Each generator gives a defining word `I = ABCDE`; the
//! defining relation is the group of all their products; the resolution is
//! the length of its shortest word; the alias chain of an effect `W` is
//! `{W·D : D in the defining relation}`.

use super::factor::Factor;
use super::standard;
use super::word::{letter, letter_index, Word};

/// Why a design cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DesignError {
    #[error("a design needs at least one factor (give --factor NAME=LOW:HIGH)")]
    NoFactors,
    #[error("too many factors ({0}); at most 32 are supported")]
    TooManyFactors(usize),
    #[error("factor `{0}` is given twice")]
    DuplicateFactor(String),
    #[error("{0}")]
    BadName(String),
    #[error("{0}")]
    TooLarge(String),
    #[error("generator `{generator}`: {message}")]
    BadGenerator { generator: String, message: String },
    #[error("generators are not independent: {0}")]
    NotIndependent(String),
    #[error("{runs} runs: {message}")]
    BadRunCount { runs: usize, message: String },
    #[error("foldover {0}")]
    BadFoldover(String),
    #[error("axial {0}")]
    BadAxial(String),
}

/// One run of the design, coded values in factor order.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// 1-based run number: the factorial runs in standard order, once per
    /// replicate, then the centre points.
    pub run: usize,
    pub center: bool,
    pub coded: Vec<f64>,
    /// 1-based replicate of this design point: of the factorial run for a
    /// factorial run, the centre point's own index for a centre point.
    pub replicate: usize,
    /// Random seed of this run's scene: the design's base seed for the first
    /// replicate, base + r − 1 for replicate r (see [`Design::seed`]).
    pub seed: u64,
    /// A run of the fold-over half (see [`Foldover`]).
    pub folded: bool,
    /// An axial (star) run: one factor at ±α, the others at 0.
    pub axial: bool,
}

/// A fold-over: every factorial run again with the signs of all factors
/// (`All`) or of one factor switched. The folded runs come after the
/// centre points, so a finished sweep of the original design is a prefix
/// of the augmented one. The combined design keeps the defining words the
/// fold leaves unchanged: the even-length ones (`All`, which de-aliases a
/// resolution-III design's main effects from two-factor interactions), or
/// those without the factor (which frees that factor and its interactions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Foldover {
    All,
    Factor(usize),
}

impl Foldover {
    /// Does the fold switch the sign of the column of `w`?
    pub fn flips(self, w: Word) -> bool {
        match self {
            Foldover::All => w.len() % 2 == 1,
            Foldover::Factor(i) => w.contains(i),
        }
    }

    /// `all` or the factor's name.
    pub fn name(self, names: &[String]) -> String {
        match self {
            Foldover::All => "all".into(),
            Foldover::Factor(i) => names[i].clone(),
        }
    }
}

/// A validated two-level design.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub factors: Vec<Factor>,
    /// `(generated factor, its word over base factors)`, in the order given.
    pub generators: Vec<(usize, Word)>,
    pub center_points: usize,
    /// Times each factorial run is repeated, each repeat with its own seed
    /// (≥ 1). Centre points are repeated by `center_points` alone.
    pub replicates: usize,
    /// Base seed: replicate r of a run (centre point c) takes seed
    /// `seed + r − 1` (`seed + c − 1`), so an unreplicated design with one
    /// centre point runs every point on `seed`, as before replicates existed.
    pub seed: u64,
    /// Fold-over runs appended after the centre points, if any.
    pub foldover: Option<Foldover>,
    /// α of the axial runs of a central composite design, appended last.
    pub axial: Option<f64>,
    /// How runs get their seeds **\[decision\]**.
    pub seeds: SeedScheme,
}

/// How the runs of a design get their seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeedScheme {
    /// Replicate r (centre point c) on seed S + r − 1 (S + c − 1): the runs
    /// of one replicate share a seed (common random numbers). The default:
    /// an unreplicated design runs every point on S, as before replicates.
    #[default]
    PerReplicate,
    /// Run k on seed S + k − 1: every run independent, as the fit's
    /// standard errors assume.
    PerRun,
}

impl SeedScheme {
    pub fn parse(s: &str) -> Result<SeedScheme, String> {
        match s.trim() {
            "per_replicate" | "per-replicate" => Ok(SeedScheme::PerReplicate),
            "per_run" | "per-run" => Ok(SeedScheme::PerRun),
            other => Err(format!("seeds `{other}`: accepted are `per_replicate` (the default) and `per_run`")),
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            SeedScheme::PerReplicate => "per_replicate",
            SeedScheme::PerRun => "per_run",
        }
    }
}

impl Design {
    /// A design from factors and generator strings (`E=ABCD` or
    /// `mu=Young*dia*cohE*e`). No generators: the full factorial.
    pub fn new(factors: Vec<Factor>, generators: &[String], center_points: usize) -> Result<Design, DesignError> {
        check_factors(&factors)?;
        let names: Vec<String> = factors.iter().map(|f| f.name.clone()).collect();
        let mut raw: Vec<(usize, Word, String)> = Vec::new();
        for g in generators {
            let (target, word) = parse_generator(g, &names)?;
            if raw.iter().any(|(t, _, _)| *t == target) {
                return Err(bad(g, format!("`{}` already has a generator", names[target])));
            }
            if word.contains(target) {
                return Err(bad(g, format!("the word for `{}` contains `{}` itself", names[target], names[target])));
            }
            raw.push((target, word, g.clone()));
        }
        let resolved = resolve_generators(&raw)?;
        let design = Design { factors, generators: resolved, center_points, replicates: 1, seed: DEFAULT_SEED, foldover: None, axial: None, seeds: SeedScheme::PerReplicate };
        design.check_distinct_columns()?;
        if design.base_factors().len() > 16 || center_points > 1000 {
            return Err(DesignError::TooLarge(format!(
                "{} factorial runs + {center_points} centre points is too large (at most 2^16 runs and 1000 centre points); use generators for a fraction",
                design.factorial_runs_checked().map_or("2^".to_string() + &design.base_factors().len().to_string(), |n| n.to_string())
            )));
        }
        Ok(design)
    }

    /// A design as a study or the command line describes it: `runs`
    /// factorial runs (minimum-aberration generators) and/or explicit
    /// generators (which must then give `runs`), or the full factorial.
    pub fn from_spec(factors: Vec<Factor>, runs: Option<usize>, generators: &[String], center_points: usize) -> Result<Design, DesignError> {
        match (runs, generators.is_empty()) {
            (Some(runs), true) => Design::with_runs(factors, runs, center_points),
            (None, _) => Design::new(factors, generators, center_points),
            (Some(runs), false) => {
                let d = Design::new(factors, generators, center_points)?;
                if d.factorial_runs() != runs {
                    return Err(DesignError::BadRunCount { runs, message: format!("the generators give {} runs", d.factorial_runs()) });
                }
                Ok(d)
            }
        }
    }

    /// A design of `runs` factorial runs with the minimum-aberration
    /// generators of [`standard`]; the first k−p factors are the base factors.
    pub fn with_runs(factors: Vec<Factor>, runs: usize, center_points: usize) -> Result<Design, DesignError> {
        check_factors(&factors)?;
        let k = factors.len();
        if !runs.is_power_of_two() || runs < 2 {
            return Err(DesignError::BadRunCount { runs, message: "a two-level factorial has a power of two runs (4, 8, 16, 32, …)".into() });
        }
        let base = runs.trailing_zeros() as usize;
        if base > k {
            return Err(DesignError::BadRunCount { runs, message: format!("the full factorial of {k} factors has only {} runs", 1usize << k) });
        }
        if runs > 1 << 16 {
            return Err(DesignError::BadRunCount { runs, message: "at most 65536 factorial runs".into() });
        }
        if runs < k + 1 {
            return Err(DesignError::BadRunCount {
                runs,
                message: format!("too few for {k} factors: {runs} runs estimate at most {} main effects; use at least {} runs", runs - 1, (k + 1).next_power_of_two()),
            });
        }
        let generators: Vec<String> = if base == k {
            Vec::new()
        } else {
            let table = standard::generators(k, runs).ok_or_else(|| DesignError::BadRunCount {
                runs,
                message: format!("no built-in minimum-aberration design for {k} factors in {runs} runs (available: {}); give --generator", standard::available()),
            })?;
            table.iter().map(|s| s.to_string()).collect()
        };
        Design::new(factors, &generators, center_points)
    }

    /// The same design with each factorial run repeated `replicates` times
    /// and seeds counted from `seed`.
    pub fn replicated(mut self, replicates: usize, seed: u64) -> Result<Design, DesignError> {
        if replicates == 0 || replicates > MAX_REPLICATES {
            return Err(DesignError::TooLarge(format!("replicates = {replicates}: give 1 to {MAX_REPLICATES} (1 = no replication)")));
        }
        if seed.checked_add((replicates.max(self.center_points) as u64).saturating_sub(1)).is_none() {
            return Err(DesignError::TooLarge(format!("seed {seed}: too large to count {replicates} replicate seeds from")));
        }
        self.replicates = replicates;
        self.seed = seed;
        Ok(self)
    }

    /// The same design augmented by a fold-over on `on`: `all`, or a
    /// factor's name (or letter).
    pub fn folded_over(mut self, on: &str) -> Result<Design, DesignError> {
        let names = self.names();
        let fold = if on.trim() == "all" {
            Foldover::All
        } else {
            Foldover::Factor(factor_ref(on.trim(), &names).ok_or_else(|| DesignError::BadFoldover(format!("`{on}`: give `all` or a factor name ({})", names.join(", "))))?)
        };
        // A fold that flips no defining word repeats the design's points on
        // the same seeds: identical runs that would pass for pure error.
        if !self.defining_relation().iter().any(|w| fold.flips(*w)) {
            return Err(DesignError::BadFoldover(format!(
                "`{on}`: the fold-over would repeat this design's points (no defining word changes sign{}); fold a resolution-III design on `all`, or on a factor of a defining word",
                if self.generators.is_empty() { ": a full factorial has none" } else { "" }
            )));
        }
        self.foldover = Some(fold);
        Ok(self)
    }

    /// Append the 2k axial runs of a central composite design: each factor at
    /// coded −α and +α with the others at 0, once per replicate, after every
    /// other run (so a finished sweep of the factorial stays a prefix).
    /// α = 1 puts them on the faces (inside the ranges); α = (2^(k−p))^(1/4)
    /// makes a full design rotatable. At most [`MAX_AXIAL`], which already
    /// reaches well outside the fitted ranges.
    pub fn with_axial(mut self, alpha: f64) -> Result<Design, DesignError> {
        if !(alpha.is_finite() && alpha > 0.0 && alpha <= MAX_AXIAL) {
            return Err(DesignError::BadAxial(format!("{alpha}: α is the coded distance of the axial runs, a number in (0, {MAX_AXIAL}] (1: on the faces; rotatable: (factorial runs)^(1/4) = {})", sig_alpha(self.factorial_runs()))));
        }
        self.axial = Some(alpha);
        Ok(self)
    }

    pub fn names(&self) -> Vec<String> {
        self.factors.iter().map(|f| f.name.clone()).collect()
    }

    /// Indices of the base factors (those without a generator), in factor order.
    pub fn base_factors(&self) -> Vec<usize> {
        (0..self.factors.len()).filter(|i| !self.generators.iter().any(|(t, _)| t == i)).collect()
    }

    /// Number of factorial runs, 2^(k−p).
    pub fn factorial_runs(&self) -> usize {
        1 << self.base_factors().len()
    }

    fn factorial_runs_checked(&self) -> Option<usize> {
        1usize.checked_shl(self.base_factors().len() as u32)
    }

    /// The defining words `I = target·word`, one per generator.
    pub fn defining_words(&self) -> Vec<Word> {
        self.generators.iter().map(|&(t, w)| w.times(Word::factor(t))).collect()
    }

    /// Every non-identity word of the defining relation (all products of the
    /// defining words), sorted by length then letters. With a fold-over,
    /// only the words whose sign it leaves unchanged.
    pub fn defining_relation(&self) -> Vec<Word> {
        let gens = self.defining_words();
        let mut words: Vec<Word> = (1u64..(1 << gens.len()))
            .map(|mask| (0..gens.len()).filter(|i| mask & (1 << i) != 0).fold(Word::IDENTITY, |acc, i| acc.times(gens[i])))
            .filter(|w| self.foldover.is_none_or(|f| !f.flips(*w)))
            .collect();
        sort_words(&mut words);
        words
    }

    /// Resolution (length of the shortest defining word); `None` for a full
    /// factorial, in which no effects are aliased.
    pub fn resolution(&self) -> Option<usize> {
        self.defining_relation().iter().map(|w| w.len()).min()
    }

    /// Word-length pattern (A_3, A_4, …, A_k): number of defining words of each
    /// length from 3 up. Minimum aberration minimises it lexicographically.
    pub fn word_length_pattern(&self) -> Vec<usize> {
        let k = self.factors.len();
        let dr = self.defining_relation();
        (3..=k.max(3)).map(|l| dr.iter().filter(|w| w.len() == l).count()).collect()
    }

    /// Alias chain of `effect`: every other word with the same column, sorted.
    pub fn aliases(&self, effect: Word) -> Vec<Word> {
        let mut a: Vec<Word> = self.defining_relation().into_iter().map(|d| effect.times(d)).collect();
        sort_words(&mut a);
        a
    }

    /// Main effects and two-factor interactions, in model order (A, B, …, AB, AC, …).
    pub fn low_order_effects(&self) -> Vec<Word> {
        let k = self.factors.len();
        let mut e: Vec<Word> = (0..k).map(Word::factor).collect();
        for i in 0..k {
            for j in i + 1..k {
                e.push(Word::factor(i).times(Word::factor(j)));
            }
        }
        e
    }

    /// Does any main effect share its column with a two-factor interaction?
    pub fn main_effects_alias_interactions(&self) -> bool {
        self.defining_relation().iter().any(|w| w.len() <= 3)
    }

    /// Generators in name syntax, e.g. `mu=Young*dia*cohE*e`.
    pub fn generator_names(&self) -> Vec<String> {
        let names = self.names();
        self.generators.iter().map(|&(t, w)| format!("{}={}", names[t], w.name(&names))).collect()
    }

    /// The runs: the factorial runs in standard order (replicate 1, then 2,
    /// …), then the centre points, then the fold-over runs in the same order.
    pub fn runs(&self) -> Vec<Run> {
        let k = self.factors.len();
        let base = self.base_factors();
        let nf = self.factorial_runs();
        let seed = |r: usize| self.seed.wrapping_add(r as u64 - 1);
        let mut runs = Vec::with_capacity(nf * self.replicates + self.center_points);
        for rep in 1..=self.replicates {
            for r in 0..nf {
                let mut coded = vec![0.0; k];
                for (bit, &f) in base.iter().enumerate() {
                    coded[f] = if (r >> bit) & 1 == 1 { 1.0 } else { -1.0 };
                }
                for &(t, w) in &self.generators {
                    coded[t] = w.sign(&coded);
                }
                runs.push(Run { run: runs.len() + 1, center: false, coded, replicate: rep, seed: seed(rep), folded: false, axial: false });
            }
        }
        let factorial: Vec<Run> = runs.clone();
        for c in 1..=self.center_points {
            runs.push(Run { run: runs.len() + 1, center: true, coded: vec![0.0; k], replicate: c, seed: seed(c), folded: false, axial: false });
        }
        if let Some(fold) = self.foldover {
            for r in factorial {
                let coded = r.coded.iter().enumerate().map(|(i, x)| if fold.flips(Word::factor(i)) { -x } else { *x }).collect();
                runs.push(Run { run: runs.len() + 1, coded, folded: true, ..r });
            }
        }
        if let Some(alpha) = self.axial {
            for rep in 1..=self.replicates {
                for i in 0..k {
                    for s in [-alpha, alpha] {
                        let mut coded = vec![0.0; k];
                        coded[i] = s;
                        runs.push(Run { run: runs.len() + 1, center: false, coded, replicate: rep, seed: seed(rep), folded: false, axial: true });
                    }
                }
            }
        }
        if self.seeds == SeedScheme::PerRun {
            for r in &mut runs {
                r.seed = seed(r.run);
            }
        }
        runs
    }

    /// Physical values of a run, in factor order.
    pub fn physical(&self, run: &Run) -> Vec<f64> {
        self.factors.iter().zip(&run.coded).map(|(f, &x)| f.physical(x)).collect()
    }

    fn check_distinct_columns(&self) -> Result<(), DesignError> {
        let names = self.names();
        for (a, &(ta, wa)) in self.generators.iter().enumerate() {
            if wa.len() < 2 {
                let same = if wa.is_identity() { "a constant column".to_string() } else { format!("the same column as `{}`", wa.name(&names)) };
                return Err(DesignError::NotIndependent(format!("`{}` would be {same} (a word needs at least two base factors)", names[ta])));
            }
            for &(tb, wb) in &self.generators[a + 1..] {
                if wa == wb {
                    return Err(DesignError::NotIndependent(format!("`{}` and `{}` would have the same column `{}`", names[ta], names[tb], wa.name(&names))));
                }
            }
        }
        Ok(())
    }
}

/// Seed of a design that names none (the scene file's default seed).
pub const DEFAULT_SEED: u64 = 1;

/// Largest α of axial runs (coded units).
pub const MAX_AXIAL: f64 = 3.0;

/// The rotatable α of `runs` factorial runs, to 3 decimals.
fn sig_alpha(runs: usize) -> String {
    format!("{:.3}", (runs as f64).powf(0.25))
}

/// Most replicates of one design.
pub const MAX_REPLICATES: usize = 100;

/// Roman numeral of a resolution (III, IV, V, …), as designs are named.
pub fn roman(r: usize) -> String {
    ["", "I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"].get(r).map_or(r.to_string(), |s| s.to_string())
}

fn bad(g: &str, message: String) -> DesignError {
    DesignError::BadGenerator { generator: g.to_string(), message }
}

fn check_factors(factors: &[Factor]) -> Result<(), DesignError> {
    if factors.is_empty() {
        return Err(DesignError::NoFactors);
    }
    if factors.len() > 32 {
        return Err(DesignError::TooManyFactors(factors.len()));
    }
    for (i, f) in factors.iter().enumerate() {
        super::factor::check_name(&f.name).map_err(DesignError::BadName)?;
        if factors[..i].iter().any(|g| g.name == f.name) {
            return Err(DesignError::DuplicateFactor(f.name.clone()));
        }
    }
    Ok(())
}

fn sort_words(words: &mut [Word]) {
    // Length first, then letter order (ABCE before ADEF).
    words.sort_by_key(|w| (w.len(), w.factors().collect::<Vec<_>>()));
}

/// Resolve one factor reference: an exact name, else (a single character) a letter.
fn factor_ref(s: &str, names: &[String]) -> Option<usize> {
    names.iter().position(|n| n == s).or_else(|| {
        let mut cs = s.chars();
        match (cs.next(), cs.next()) {
            (Some(c), None) => letter_index(c).filter(|&i| i < names.len()),
            _ => None,
        }
    })
}

/// Parse `TARGET=WORD`. WORD is names joined by `*`, or letters by position.
fn parse_generator(g: &str, names: &[String]) -> Result<(usize, Word), DesignError> {
    let letters_known: String = (0..names.len()).map(letter).collect();
    let accepted = format!(
        "expected NAME=WORD, WORD being factor names joined by `*` (e.g. {}={}) or factor letters by position ({})",
        names.last().map_or("E", |s| s.as_str()),
        names.iter().take(names.len().saturating_sub(1)).cloned().collect::<Vec<_>>().join("*"),
        names.iter().enumerate().map(|(i, n)| format!("{}={n}", letter(i))).collect::<Vec<_>>().join(", ")
    );
    let (lhs, rhs) = g.split_once('=').ok_or_else(|| bad(g, accepted.clone()))?;
    let (lhs, rhs) = (lhs.trim(), rhs.trim());
    let target = factor_ref(lhs, names).ok_or_else(|| bad(g, format!("unknown factor `{lhs}`; {accepted}")))?;
    let mut word = Word::IDENTITY;
    let mut add = |i: usize, part: &str| -> Result<(), DesignError> {
        if word.contains(i) {
            return Err(bad(g, format!("`{part}` appears twice in the word")));
        }
        word = word.times(Word::factor(i));
        Ok(())
    };
    if rhs.contains('*') || names.iter().any(|n| n == rhs) {
        for part in rhs.split('*').map(str::trim) {
            let i = names.iter().position(|n| n == part).or_else(|| factor_ref(part, names));
            let i = i.ok_or_else(|| bad(g, format!("unknown factor `{part}`; known factors: {}", names.join(", "))))?;
            add(i, part)?;
        }
    } else {
        if rhs.is_empty() {
            return Err(bad(g, format!("empty word; {accepted}")));
        }
        for c in rhs.chars() {
            let i = letter_index(c)
                .filter(|&i| i < names.len())
                .ok_or_else(|| bad(g, format!("`{c}` is not a factor letter (letters here: {letters_known}) nor is `{rhs}` a factor name; {accepted}")))?;
            add(i, &c.to_string())?;
        }
    }
    Ok((target, word))
}

/// Substitute generated factors inside words until every word uses base
/// factors only; a cycle (`D=AE`, `E=BD`) means the generators are not
/// independent.
fn resolve_generators(raw: &[(usize, Word, String)]) -> Result<Vec<(usize, Word)>, DesignError> {
    let targets: Vec<usize> = raw.iter().map(|r| r.0).collect();
    fn resolve(i: usize, raw: &[(usize, Word, String)], targets: &[usize], stack: &mut Vec<usize>) -> Result<Word, DesignError> {
        if stack.contains(&i) {
            let cycle: Vec<String> = stack.iter().map(|&j| raw[j].2.clone()).collect();
            return Err(DesignError::NotIndependent(format!("{} define each other in a cycle", cycle.join(", "))));
        }
        stack.push(i);
        let mut out = Word::IDENTITY;
        for f in raw[i].1.factors() {
            match targets.iter().position(|&t| t == f) {
                Some(j) => out = out.times(resolve(j, raw, targets, stack)?),
                None => out = out.times(Word::factor(f)),
            }
        }
        stack.pop();
        Ok(out)
    }
    (0..raw.len())
        .map(|i| Ok((raw[i].0, resolve(i, raw, &targets, &mut Vec::new())?)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factors(k: usize) -> Vec<Factor> {
        (0..k).map(|i| Factor::new(letter(i).to_string(), -1.0, 1.0).unwrap()).collect()
    }

    fn gens(g: &[&str]) -> Vec<String> {
        g.iter().map(|s| s.to_string()).collect()
    }

    /// Axial runs come last, 2k per replicate: factor i at −α then +α, the
    /// others at 0, on their replicate's seed; the design file writes α as
    /// a number and ±1/0 as integers, so a factorial sweep is a prefix.
    #[test]
    fn axial_runs_come_last_on_their_replicates_seeds() {
        let d = Design::new(factors(2), &[], 1).unwrap().replicated(2, 10).unwrap().with_axial(1.5).unwrap();
        let runs = d.runs();
        assert_eq!(runs.len(), 4 * 2 + 1 + 4 * 2);
        let axial: Vec<(Vec<f64>, usize, u64)> = runs.iter().filter(|r| r.axial).map(|r| (r.coded.clone(), r.replicate, r.seed)).collect();
        assert_eq!(axial[..4], [(vec![-1.5, 0.0], 1, 10), (vec![1.5, 0.0], 1, 10), (vec![0.0, -1.5], 1, 10), (vec![0.0, 1.5], 1, 10)]);
        assert_eq!(axial[4], (vec![-1.5, 0.0], 2, 11));
        assert!(runs[..9].iter().all(|r| !r.axial) && runs[9..].iter().all(|r| r.axial && !r.center));
        let doc = crate::doe::design_file::DesignDoc::new(&d);
        assert_eq!(doc.axial, Some(1.5));
        assert_eq!(doc.runs[9].coded["A"], serde_json::json!(-1.5));
        assert_eq!(doc.runs[9].coded["B"], serde_json::json!(0));
        let plain = crate::doe::design_file::DesignDoc::new(&Design::new(factors(2), &[], 1).unwrap().replicated(2, 10).unwrap());
        assert!(plain.is_prefix_of(&doc, 10));
        for bad in [0.0, -1.0, 3.5, f64::NAN] {
            let e = Design::new(factors(2), &[], 1).unwrap().with_axial(bad).unwrap_err().to_string();
            assert!(e.contains("rotatable") && e.contains("1.414"), "{bad}: {e}");
        }
    }

    /// A design read back from its file is the same design: the centre of
    /// 100–300 µm is 0.00019999999999999998 m, which serde_json's default
    /// float parser does not read back exactly (a resumed thesis-none sweep
    /// refused its own directory until `float_roundtrip` was enabled).
    #[test]
    fn a_design_file_reads_back_as_the_same_design() {
        let factors = vec![Factor::new("diameter_m", 100e-6, 300e-6).unwrap(), Factor::new("restitution", 0.4, 0.8).unwrap()];
        let doc = crate::doe::design_file::DesignDoc::new(&Design::new(factors, &[], 3).unwrap());
        let centre = &doc.runs.last().unwrap().physical;
        assert_eq!(centre["diameter_m"], serde_json::json!(0.00019999999999999998));
        let back: crate::doe::design_file::DesignDoc = serde_json::from_str(&serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        assert_eq!(back, doc);
        assert!(back.is_prefix_of(&doc, 1));
    }

    #[test]
    fn full_factorial_is_in_standard_order() {
        let d = Design::new(factors(3), &[], 1).unwrap();
        let runs = d.runs();
        assert_eq!(runs.len(), 9);
        assert_eq!(runs[0].coded, vec![-1.0, -1.0, -1.0]);
        assert_eq!(runs[1].coded, vec![1.0, -1.0, -1.0]);
        assert_eq!(runs[2].coded, vec![-1.0, 1.0, -1.0]);
        assert_eq!(runs[7].coded, vec![1.0, 1.0, 1.0]);
        assert!(runs[8].center && runs[8].coded == vec![0.0; 3]);
        assert_eq!(d.resolution(), None);
    }

    /// 2² × 3 replicates + 2 centre points: the four factorial runs three
    /// times in standard order (runs 1–12), replicate r on seed 40 + r − 1,
    /// then the centre points on seeds 40 and 41.
    #[test]
    fn replicates_repeat_the_factorial_runs_with_their_own_seeds() {
        let d = Design::new(factors(2), &[], 2).unwrap().replicated(3, 40).unwrap();
        let runs = d.runs();
        assert_eq!(runs.len(), 14);
        assert_eq!(runs.iter().map(|r| r.run).collect::<Vec<_>>(), (1..=14).collect::<Vec<_>>());
        for r in &runs[..12] {
            assert_eq!(r.coded, runs[(r.run - 1) % 4].coded);
            assert_eq!((r.replicate, r.seed), ((r.run - 1) / 4 + 1, 40 + (r.run as u64 - 1) / 4));
        }
        assert_eq!(runs[12..].iter().map(|r| (r.center, r.replicate, r.seed)).collect::<Vec<_>>(), [(true, 1, 40), (true, 2, 41)]);
        // Unreplicated, one centre point: every run on the base seed.
        assert!(Design::new(factors(3), &[], 1).unwrap().runs().iter().all(|r| r.seed == DEFAULT_SEED && r.replicate == 1));
        assert!(Design::new(factors(2), &[], 0).unwrap().replicated(0, 1).unwrap_err().to_string().contains("give 1 to 100"));
        assert!(Design::new(factors(2), &[], 0).unwrap().replicated(2, u64::MAX).is_err());
        // Per-run seeds: run k on 40 + k − 1, replicates kept.
        let d = Design { seeds: SeedScheme::PerRun, ..Design::new(factors(2), &[], 2).unwrap().replicated(3, 40).unwrap() };
        let runs = d.runs();
        assert!(runs.iter().all(|r| r.seed == 40 + r.run as u64 - 1));
        assert_eq!(runs[5].replicate, 2);
        assert!(SeedScheme::parse("per_seed").unwrap_err().contains("per_run"));
    }

    /// 2^(3-1) with C = AB (I = ABC, resolution III), folded over on all
    /// factors: the 4 folded runs are the other half, so the whole is the
    /// 2³ (nothing aliased). Folded on A only: ABC contains A, so it drops
    /// out too. 2^(5-2) III (D = AB, E = AC) folded on all keeps the
    /// even word BCDE: resolution IV, main effects clear.
    #[test]
    fn foldovers_de_alias_and_follow_the_centre_points() {
        let d = Design::new(factors(3), &gens(&["C=AB"]), 1).unwrap();
        assert_eq!(d.resolution(), Some(3));
        let f = d.clone().folded_over("all").unwrap();
        let runs = f.runs();
        assert_eq!(runs.len(), 9);
        assert!(runs[4].center && !runs[4].folded && runs[5..].iter().all(|r| r.folded && !r.center));
        for (a, b) in runs[..4].iter().zip(&runs[5..]) {
            assert!(a.coded.iter().zip(&b.coded).all(|(x, y)| *x == -y));
        }
        let mut points: Vec<Vec<i64>> = runs.iter().filter(|r| !r.center).map(|r| r.coded.iter().map(|x| *x as i64).collect()).collect();
        points.sort();
        points.dedup();
        assert_eq!(points.len(), 8, "the fold-over completes the 2³");
        assert_eq!(f.resolution(), None);
        let on_a = d.folded_over("A").unwrap();
        assert_eq!(on_a.resolution(), None);
        assert!(on_a.runs()[5..].iter().zip(&on_a.runs()[..4]).all(|(b, a)| b.coded[0] == -a.coded[0] && b.coded[1] == a.coded[1]));
        let d5 = Design::new(factors(5), &gens(&["D=AB", "E=AC"]), 0).unwrap().folded_over("all").unwrap();
        assert_eq!(d5.resolution(), Some(4));
        assert!(!d5.main_effects_alias_interactions());
        assert!(Design::new(factors(3), &[], 0).unwrap().folded_over("Z").unwrap_err().to_string().contains("give `all` or a factor name"));
        // Folds that change nothing are refused: a full factorial, and `all`
        // on a resolution-IV design (every defining word even).
        assert!(Design::new(factors(3), &[], 0).unwrap().folded_over("all").unwrap_err().to_string().contains("would repeat"));
        assert!(Design::new(factors(4), &gens(&["D=ABC"]), 0).unwrap().folded_over("all").unwrap_err().to_string().contains("would repeat"));
    }

    #[test]
    fn half_fraction_e_abcd_is_resolution_five() {
        let d = Design::new(factors(5), &gens(&["E=ABCD"]), 0).unwrap();
        assert_eq!(d.resolution(), Some(5));
        assert_eq!(d.factorial_runs(), 16);
        assert!(!d.main_effects_alias_interactions());
        // E is aliased with ABCD; AB with CDE.
        assert_eq!(d.aliases(Word::factor(4)).iter().map(|w| w.letters()).collect::<Vec<_>>(), vec!["ABCD"]);
        assert_eq!(d.aliases(Word(0b11))[0].letters(), "CDE");
    }

    #[test]
    fn quarter_fraction_of_six_is_resolution_four() {
        let d = Design::new(factors(6), &gens(&["E=ABC", "F=BCD"]), 0).unwrap();
        assert_eq!(d.resolution(), Some(4));
        let dr: Vec<String> = d.defining_relation().iter().map(|w| w.letters()).collect();
        assert_eq!(dr, vec!["ABCE", "ADEF", "BCDF"]);
    }

    #[test]
    fn name_and_letter_syntax_agree() {
        let names = ["Young", "dia", "cohE", "e", "mu"];
        let f: Vec<Factor> = names.iter().map(|n| Factor::new(*n, 0.0, 1.0).unwrap()).collect();
        let a = Design::new(f.clone(), &gens(&["mu=Young*dia*cohE*e"]), 0).unwrap();
        let b = Design::new(f, &gens(&["E=ABCD"]), 0).unwrap();
        assert_eq!(a.generators, b.generators);
        assert_eq!(a.generator_names(), vec!["mu=Young*dia*cohE*e"]);
    }

    #[test]
    fn bad_generators_are_refused_with_reasons() {
        let e = Design::new(factors(4), &gens(&["D=ABX"]), 0).unwrap_err();
        assert!(e.to_string().contains("`X` is not a factor letter"), "{e}");
        let e = Design::new(factors(4), &gens(&["D=A"]), 0).unwrap_err();
        assert!(matches!(e, DesignError::NotIndependent(_)), "{e}");
        let e = Design::new(factors(5), &gens(&["D=AB", "E=AB"]), 0).unwrap_err();
        assert!(e.to_string().contains("same column"), "{e}");
        let e = Design::new(factors(5), &gens(&["D=AE", "E=BD"]), 0).unwrap_err();
        assert!(e.to_string().contains("cycle"), "{e}");
        let e = Design::new(factors(4), &gens(&["Q=ABC"]), 0).unwrap_err();
        assert!(e.to_string().contains("unknown factor `Q`"), "{e}");
        let e = Design::new(factors(4), &gens(&["D=ABD"]), 0).unwrap_err();
        assert!(e.to_string().contains("contains `D` itself"), "{e}");
    }

    #[test]
    fn generated_factors_inside_words_are_substituted() {
        // F = DE with D = AB, E = AC gives F = BC.
        let d = Design::new(factors(6), &gens(&["D=AB", "E=AC", "F=DE"]), 0).unwrap();
        assert_eq!(d.generators[2].1.letters(), "BC");
    }

    proptest::proptest! {
        /// For random generator sets: every column is balanced, every pair of
        /// main-effect columns is orthogonal, and every alias the design
        /// reports has exactly the column of the effect it is listed under.
        #[test]
        fn printed_aliases_equal_column_products(base in 2usize..6, words in proptest::collection::vec(3u64..64, 1..4)) {
            let words: Vec<u64> = words.into_iter().map(|w| w & ((1 << base) - 1)).filter(|w| w.count_ones() >= 2).collect();
            let mut uniq = words.clone();
            uniq.sort();
            uniq.dedup();
            proptest::prop_assume!(!uniq.is_empty() && uniq.len() == words.len());
            let k = base + uniq.len();
            let g: Vec<String> = uniq.iter().enumerate().map(|(j, &w)| format!("{}={}", letter(base + j), Word(w).letters())).collect();
            let d = Design::new(factors(k), &g, 0).unwrap();
            let runs = d.runs();
            let col = |w: Word| runs.iter().map(|r| w.sign(&r.coded)).collect::<Vec<f64>>();
            for i in 0..k {
                proptest::prop_assert_eq!(col(Word::factor(i)).iter().sum::<f64>(), 0.0);
                for j in i + 1..k {
                    let dot: f64 = col(Word::factor(i)).iter().zip(col(Word::factor(j))).map(|(a, b)| a * b).sum();
                    // Orthogonal unless the two main effects are aliased (resolution II is refused).
                    proptest::prop_assert_eq!(dot, 0.0);
                }
            }
            for e in d.low_order_effects() {
                for a in d.aliases(e) {
                    proptest::prop_assert_eq!(col(a), col(e));
                }
            }
        }
    }

    #[test]
    fn run_counts_are_checked() {
        let e = Design::with_runs(factors(8), 8, 0).unwrap_err();
        assert!(e.to_string().contains("too few for 8 factors"), "{e}");
        let e = Design::with_runs(factors(4), 12, 0).unwrap_err();
        assert!(e.to_string().contains("power of two"), "{e}");
        let e = Design::with_runs(factors(3), 16, 0).unwrap_err();
        assert!(e.to_string().contains("only 8 runs"), "{e}");
        assert_eq!(Design::with_runs(factors(4), 16, 0).unwrap().generators.len(), 0);
    }
}
