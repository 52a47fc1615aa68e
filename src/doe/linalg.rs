//! The linear algebra of fits and inversions, on faer: numerical rank,
//! least squares (Householder QR) and square solves (LU with partial
//! pivoting). Matrices are given as columns (`cols[j][i]` = row i of
//! column j) or as rows, whichever the caller has.

use faer::Mat;
use faer::linalg::solvers::{Solve, SolveLstsq};

/// A matrix from its columns (all of one length).
fn from_columns(cols: &[Vec<f64>]) -> Mat<f64> {
    let n = cols.first().map_or(0, Vec::len);
    Mat::from_fn(n, cols.len(), |i, j| cols[j][i])
}

/// Numerical rank of the matrix with columns `cols`: the singular values
/// above `rel_tol` × the largest. 0 for an empty or all-zero matrix.
pub fn rank(cols: &[Vec<f64>], rel_tol: f64) -> usize {
    if cols.is_empty() || cols[0].is_empty() {
        return 0;
    }
    let Ok(s) = from_columns(cols).singular_values() else { return 0 };
    let top = s.first().copied().unwrap_or(0.0);
    if !(top > 0.0) {
        return 0;
    }
    s.iter().filter(|&&v| v > rel_tol * top).count()
}

/// For each candidate column in turn: does it raise the rank of `base`
/// plus the candidates kept before it? (Greedy, in order: a column that is
/// a linear combination of earlier ones is not kept.)
pub fn independent_columns(base: &[Vec<f64>], candidates: &[Vec<f64>], rel_tol: f64) -> Vec<bool> {
    let mut kept: Vec<Vec<f64>> = base.to_vec();
    let mut r = rank(&kept, rel_tol);
    candidates
        .iter()
        .map(|c| {
            kept.push(c.clone());
            let r2 = rank(&kept, rel_tol);
            if r2 > r {
                r = r2;
                true
            } else {
                kept.pop();
                false
            }
        })
        .collect()
}

/// Least squares x minimising |A x − b| with A given by its columns
/// (Householder QR); `None` with fewer rows than columns or a non-finite
/// result (the caller guarantees full column rank).
pub fn least_squares(cols: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let a = from_columns(cols);
    if a.nrows() < a.ncols() || a.nrows() != b.len() {
        return None;
    }
    let rhs = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
    let x = a.qr().solve_lstsq(&rhs);
    let x: Vec<f64> = (0..a.ncols()).map(|j| x[(j, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solve the square system A x = b, A given by its rows, by LU with partial
/// pivoting; `None` when A is singular (a non-finite solution).
pub fn solve(rows: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let m = rows.len();
    if m == 0 || rows.iter().any(|r| r.len() != m) || b.len() != m {
        return None;
    }
    let a = Mat::<f64>::from_fn(m, m, |i, j| rows[i][j]);
    let rhs = Mat::<f64>::from_fn(m, 1, |i, _| b[i]);
    let x = a.partial_piv_lu().solve(&rhs);
    let x: Vec<f64> = (0..m).map(|i| x[(i, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Inverse of the square matrix with rows `rows` (LU with partial
/// pivoting, one solve per unit column); `None` when it is singular.
pub fn inverse(rows: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let m = rows.len();
    let cols: Vec<Vec<f64>> = (0..m).map(|j| solve(rows, &(0..m).map(|i| if i == j { 1.0 } else { 0.0 }).collect::<Vec<_>>())).collect::<Option<_>>()?;
    Some((0..m).map(|i| (0..m).map(|j| cols[j][i]).collect()).collect())
}

/// Lower Cholesky factor L (L Lᵀ = A) of the symmetric matrix with rows
/// `rows`. A semi-definite A (a zero variance) is factored after adding
/// 1e-12 of its largest diagonal to the diagonal; `None` when it is not
/// positive semi-definite.
pub fn cholesky(rows: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let m = rows.len();
    if rows.iter().any(|r| r.len() != m) {
        return None;
    }
    let top = (0..m).map(|i| rows[i][i]).fold(0.0f64, f64::max);
    if top == 0.0 && rows.iter().flatten().all(|v| *v == 0.0) {
        return Some(vec![vec![0.0; m]; m]);
    }
    for jitter in [0.0, 1e-12 * top] {
        let a = Mat::<f64>::from_fn(m, m, |i, j| rows[i][j] + if i == j { jitter } else { 0.0 });
        if let Ok(llt) = a.llt(faer::Side::Lower) {
            let l = llt.L();
            return Some((0..m).map(|i| (0..m).map(|j| if j <= i { l[(i, j)] } else { 0.0 }).collect()).collect());
        }
    }
    None
}

/// The Gram matrix AᵀA of the matrix with columns `cols`.
pub fn gram(cols: &[Vec<f64>]) -> Vec<Vec<f64>> {
    cols.iter().map(|a| cols.iter().map(|b| a.iter().zip(b).map(|(x, y)| x * y).sum()).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_of_dependent_and_independent_columns() {
        let ones = vec![1.0; 4];
        let a = vec![-1.0, 1.0, -1.0, 1.0];
        let b = vec![-1.0, -1.0, 1.0, 1.0];
        let ab: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x * y).collect();
        let sum: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 2.0 * x - 3.0 * y + 0.5).collect();
        assert_eq!(rank(&[ones.clone(), a.clone(), b.clone(), ab.clone()], 1e-9), 4);
        assert_eq!(rank(&[ones.clone(), a.clone(), b.clone(), sum.clone()], 1e-9), 3);
        assert_eq!(independent_columns(&[ones], &[a.clone(), sum, b, ab], 1e-9), [true, true, false, true]);
        assert_eq!(rank(&[vec![0.0; 3]], 1e-9), 0);
        assert_eq!(rank(&[], 1e-9), 0);
    }

    /// By hand: 2x + y = 5, x − y = 1 → x = 2, y = 1; the fit of
    /// y = c0 + c1·t through (0, 1), (1, 3), (2, 5) is exact: c = (1, 2).
    #[test]
    fn solves_and_least_squares_by_hand() {
        let x = solve(&[vec![2.0, 1.0], vec![1.0, -1.0]], &[5.0, 1.0]).unwrap();
        assert!((x[0] - 2.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14, "{x:?}");
        assert!(solve(&[vec![1.0, 2.0], vec![2.0, 4.0]], &[1.0, 2.0]).is_none(), "singular");
        let c = least_squares(&[vec![1.0; 3], vec![0.0, 1.0, 2.0]], &[1.0, 3.0, 5.0]).unwrap();
        assert!((c[0] - 1.0).abs() < 1e-14 && (c[1] - 2.0).abs() < 1e-14, "{c:?}");
        assert!(least_squares(&[vec![1.0], vec![2.0]], &[1.0]).is_none(), "fewer rows than columns");
    }

    /// By hand: [[2, 1], [1, 1]]⁻¹ = [[1, −1], [−1, 2]]; the Gram matrix of
    /// columns (1, 1), (0, 1) is [[2, 1], [1, 1]].
    #[test]
    fn inverse_and_gram_by_hand() {
        let g = gram(&[vec![1.0, 1.0], vec![0.0, 1.0]]);
        assert_eq!(g, vec![vec![2.0, 1.0], vec![1.0, 1.0]]);
        let inv = inverse(&g).unwrap();
        for (r, want) in inv.iter().zip([[1.0, -1.0], [-1.0, 2.0]]) {
            assert!(r.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-14), "{inv:?}");
        }
        assert!(inverse(&[vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
        // [[4, 2], [2, 2]] = L Lᵀ with L = [[2, 0], [1, 1]].
        let l = cholesky(&[vec![4.0, 2.0], vec![2.0, 2.0]]).unwrap();
        assert!((l[0][0] - 2.0).abs() < 1e-14 && (l[1][0] - 1.0).abs() < 1e-14 && (l[1][1] - 1.0).abs() < 1e-14 && l[0][1] == 0.0, "{l:?}");
        assert!(cholesky(&[vec![1.0, 2.0], vec![2.0, 1.0]]).is_none(), "indefinite");
        assert!(cholesky(&[vec![1.0, 0.0], vec![0.0, 0.0]]).is_some(), "a zero variance is semi-definite");
        assert_eq!(cholesky(&[vec![0.0; 2], vec![0.0; 2]]).unwrap(), vec![vec![0.0; 2]; 2], "an exact fit's zero covariance");
    }
}
