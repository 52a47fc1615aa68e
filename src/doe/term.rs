//! Model terms in coded units: a product of distinct factors (a [`Word`]:
//! main effect, interaction) or a pure quadratic x_i², estimable only when
//! a design has runs off its two levels (axial runs, docs/doe.md#axial-runs-and-quadratic-terms).

use super::word::Word;

/// One term of a response equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// Π_{i ∈ word} x_i.
    Product(Word),
    /// x_i².
    Square(usize),
}

impl From<Word> for Term {
    fn from(w: Word) -> Term {
        Term::Product(w)
    }
}

impl Term {
    /// The term's value at coded point `x`.
    pub fn value(self, x: &[f64]) -> f64 {
        match self {
            Term::Product(w) => w.sign(x),
            Term::Square(i) => x[i] * x[i],
        }
    }

    /// ∂(term)/∂x_i at `x`: the product of the other factors, or 2·x_i.
    pub fn derivative(self, i: usize, x: &[f64]) -> f64 {
        match self {
            Term::Product(w) if w.contains(i) => w.times(Word::factor(i)).sign(x),
            Term::Square(j) if j == i => 2.0 * x[i],
            _ => 0.0,
        }
    }

    /// `friction*cohE`, `friction^2`, `1` for the identity.
    pub fn name(self, names: &[String]) -> String {
        match self {
            Term::Product(w) => w.name(names),
            Term::Square(i) => format!("{}^2", names[i]),
        }
    }

    /// The word of a product term.
    pub fn word(self) -> Option<Word> {
        match self {
            Term::Product(w) => Some(w),
            Term::Square(_) => None,
        }
    }

    /// Factors the term contains.
    pub fn factors(self) -> Vec<usize> {
        match self {
            Term::Product(w) => w.factors().collect(),
            Term::Square(i) => vec![i],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_derivatives_by_hand() {
        let x = [0.5, -2.0, 3.0];
        let ab = Term::Product(Word(0b011));
        assert_eq!(ab.value(&x), -1.0);
        assert_eq!((ab.derivative(0, &x), ab.derivative(1, &x), ab.derivative(2, &x)), (-2.0, 0.5, 0.0));
        let c2 = Term::Square(2);
        assert_eq!(c2.value(&x), 9.0);
        assert_eq!((c2.derivative(2, &x), c2.derivative(0, &x)), (6.0, 0.0));
        let names = ["mu".to_string(), "E".to_string(), "cohE".to_string()];
        assert_eq!((ab.name(&names), c2.name(&names)), ("mu*E".to_string(), "cohE^2".to_string()));
    }
}
