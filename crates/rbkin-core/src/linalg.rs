//! Linear solves with the constraint Jacobian Φq (m rows, n columns).
//!
//! One entry point, [`Factored`], serves the position, velocity and acceleration solves:
//! `solve(b)` returns the minimum-norm least-squares x of Φq x = b. That is J⁻¹ b for a
//! square regular J (a fully driven mechanism), the smallest correction for a mechanism
//! with free coordinates (so a Newton step moves it as little as possible and the assembly
//! branch is kept), and a consistent answer for redundant constraints.
//!
//! - Small systems (n ≤ [`DENSE_LIMIT`]) are dense: LU with partial pivoting when J is
//!   square and regular, otherwise an SVD pseudo-inverse, which also gives the rank.
//! - Large systems use the sparsity of Φq (each row touches at most two bodies): a sparse
//!   Cholesky factorization of J Jᵀ, x = Jᵀ (J Jᵀ)⁻¹ b, plus one step of iterative
//!   refinement to undo the squared condition number. For a chain J Jᵀ is banded, so the
//!   cost grows linearly with the number of links. If J Jᵀ is not positive definite
//!   (rank-deficient J), the dense SVD path takes over.

use crate::constraint::Row;
use nalgebra::{DMatrix, DVector};
use nalgebra_sparse::{factorization::CscCholesky, CooMatrix, CscMatrix, CsrMatrix};

/// Above this many coordinates the sparse path is used.
pub const DENSE_LIMIT: usize = 48;

/// Relative threshold on singular values (and LU pivots) below which J is treated as singular.
pub const RANK_TOL: f64 = 1e-10;

/// Φq assembled from rows, factored once and solved against several right-hand sides.
pub enum Factored {
    /// Square and regular: LU.
    Lu { lu: nalgebra::linalg::LU<f64, nalgebra::Dyn, nalgebra::Dyn> },
    /// Pseudo-inverse from the SVD (any shape, any rank).
    Pinv { pinv: DMatrix<f64>, rank: usize },
    /// Sparse normal equations of a full-row-rank J.
    Sparse { j: CsrMatrix<f64>, jt: CsrMatrix<f64>, chol: CscCholesky<f64> },
}

/// Dense J from rows.
pub fn dense(rows: &[Row], n: usize) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(rows.len(), n);
    for (r, row) in rows.iter().enumerate() {
        for (body, g) in [(row.a, row.ja), (row.b, row.jb)] {
            if let Some(c) = body.col() {
                for k in 0..3 {
                    j[(r, c + k)] += g[k];
                }
            }
        }
    }
    j
}

fn sparse(rows: &[Row], n: usize) -> CsrMatrix<f64> {
    let mut coo = CooMatrix::new(rows.len(), n);
    for (r, row) in rows.iter().enumerate() {
        for (body, g) in [(row.a, row.ja), (row.b, row.jb)] {
            if let Some(c) = body.col() {
                for (k, v) in g.iter().enumerate() {
                    if *v != 0.0 {
                        coo.push(r, c + k, *v);
                    }
                }
            }
        }
    }
    CsrMatrix::from(&coo)
}

/// Numerical rank of a dense matrix from its singular values.
pub fn rank(j: &DMatrix<f64>) -> usize {
    if j.nrows() == 0 || j.ncols() == 0 {
        return 0;
    }
    let sv = j.clone().svd(false, false).singular_values;
    let smax = sv.iter().cloned().fold(0.0, f64::max);
    sv.iter().filter(|s| **s > RANK_TOL * smax.max(1e-300)).count()
}

fn pinv(j: DMatrix<f64>) -> Factored {
    let (m, n) = j.shape();
    if m == 0 {
        return Factored::Pinv { pinv: DMatrix::zeros(n, 0), rank: 0 };
    }
    let svd = j.svd(true, true);
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let tol = RANK_TOL * smax.max(1e-300);
    let rank = svd.singular_values.iter().filter(|s| **s > tol).count();
    let pinv = match svd.pseudo_inverse(tol) {
        Ok(p) => p,
        Err(_) => DMatrix::zeros(n, m),
    };
    Factored::Pinv { pinv, rank }
}

impl Factored {
    /// Factors Φq given by `rows` over `n` coordinates.
    pub fn new(rows: &[Row], n: usize) -> Factored {
        let m = rows.len();
        if n > DENSE_LIMIT && m > 0 {
            let j = sparse(rows, n);
            let jt = j.transpose();
            let jjt = &j * &jt;
            if let Ok(chol) = CscCholesky::factor(&CscMatrix::from(&jjt)) {
                let ok = chol.l().values().iter().all(|v| v.is_finite());
                let diag_ok = {
                    let l = chol.l();
                    let mut dmin = f64::INFINITY;
                    let mut dmax: f64 = 0.0;
                    for c in 0..l.ncols() {
                        let col = l.col(c);
                        if let Some(pos) = col.row_indices().iter().position(|r| *r == c) {
                            let d = col.values()[pos].abs();
                            dmin = dmin.min(d);
                            dmax = dmax.max(d);
                        }
                    }
                    // Pivots of J Jᵀ are squares of J's scale, so compare square roots.
                    dmin > RANK_TOL.sqrt() * dmax
                };
                if ok && diag_ok {
                    return Factored::Sparse { j, jt, chol };
                }
            }
            return pinv(dense(rows, n));
        }
        if m == n && n > 0 {
            let lu = dense(rows, n).lu();
            let u = lu.u();
            let (mut dmin, mut dmax) = (f64::INFINITY, 0.0f64);
            for k in 0..n {
                dmin = dmin.min(u[(k, k)].abs());
                dmax = dmax.max(u[(k, k)].abs());
            }
            if dmin > RANK_TOL * dmax && dmax > 0.0 {
                return Factored::Lu { lu };
            }
        }
        pinv(dense(rows, n))
    }

    /// Rank of Φq.
    pub fn rank(&self) -> usize {
        match self {
            Factored::Lu { lu } => lu.l().nrows(),
            Factored::Pinv { rank, .. } => *rank,
            Factored::Sparse { j, .. } => j.nrows(),
        }
    }

    /// Minimum-norm least-squares solution of Φq x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        match self {
            Factored::Lu { lu } => {
                let bv = DVector::from_column_slice(b);
                lu.solve(&bv).map(|x| x.as_slice().to_vec()).unwrap_or_else(|| vec![0.0; b.len()])
            }
            Factored::Pinv { pinv, .. } => (pinv * DVector::from_column_slice(b)).as_slice().to_vec(),
            Factored::Sparse { j, jt, chol } => {
                let normal = |rhs: &DVector<f64>| -> DVector<f64> {
                    let y = chol.solve(rhs);
                    let y = DVector::from_column_slice(y.as_slice());
                    spmv(jt, &y)
                };
                let bv = DVector::from_column_slice(b);
                let mut x = normal(&bv);
                // One step of iterative refinement.
                let r = &bv - spmv(j, &x);
                x += normal(&r);
                x.as_slice().to_vec()
            }
        }
    }
}

/// Sparse matrix times dense vector.
fn spmv(a: &CsrMatrix<f64>, x: &DVector<f64>) -> DVector<f64> {
    let mut y = DVector::zeros(a.nrows());
    for (r, row) in a.row_iter().enumerate() {
        let mut s = 0.0;
        for (c, v) in row.col_indices().iter().zip(row.values()) {
            s += v * x[*c];
        }
        y[r] = s;
    }
    y
}
