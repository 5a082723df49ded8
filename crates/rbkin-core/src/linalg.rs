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
use nalgebra_sparse::{factorization::CscCholesky, CscMatrix};

/// Above this many coordinates the sparse path is used.
pub const DENSE_LIMIT: usize = 20;

/// Relative threshold on singular values (and LU pivots) below which J is treated as singular.
pub const RANK_TOL: f64 = 1e-10;

/// Φq assembled from rows, factored once and solved against several right-hand sides.
pub enum Factored {
    /// Square and regular: LU.
    Lu { lu: nalgebra::linalg::LU<f64, nalgebra::Dyn, nalgebra::Dyn> },
    /// Dense normal equations of a full-row-rank J with more columns than rows (a
    /// mechanism with free coordinates): x = Jᵀ (J Jᵀ)⁻¹ b.
    Normal { j: DMatrix<f64>, chol: nalgebra::linalg::Cholesky<f64, nalgebra::Dyn> },
    /// Pseudo-inverse from the SVD (any shape, any rank).
    Pinv { pinv: DMatrix<f64>, rank: usize },
    /// Sparse normal equations J Jᵀ of a full-row-rank J.
    Sparse { normal: SparseNormal, rows: Vec<Row> },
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
            let mut normal = SparseNormal::new(rows, n);
            if normal.factor(rows, &vec![[1.0; 3]; n / 3]) {
                return Factored::Sparse { normal, rows: rows.to_vec() };
            }
            return pinv(dense(rows, n));
        }
        Factored::dense_or_pinv(rows, n)
    }

    /// Dense LU, or the SVD pseudo-inverse where J is not square and regular.
    pub fn dense_or_pinv(rows: &[Row], n: usize) -> Factored {
        let m = rows.len();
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
        if m < n && m > 0 {
            let j = dense(rows, n);
            let jjt = &j * j.transpose();
            let dmax = (0..m).map(|k| jjt[(k, k)]).fold(0.0, f64::max);
            if let Some(chol) = jjt.cholesky() {
                let l = chol.l_dirty();
                let dmin = (0..m).map(|k| l[(k, k)] * l[(k, k)]).fold(f64::INFINITY, f64::min);
                // Pivots of J Jᵀ are squares of J's singular scale: accept a condition number
                // of J up to 1e6 here (the squared one stays 1e12, and refinement recovers the
                // digits); worse goes to the SVD, which also finds the rank.
                if dmin > 1e-12 * dmax {
                    return Factored::Normal { j, chol };
                }
            }
            return pinv(j);
        }
        pinv(dense(rows, n))
    }

    /// Rank of Φq.
    pub fn rank(&self) -> usize {
        match self {
            Factored::Lu { lu } => lu.l().nrows(),
            Factored::Pinv { rank, .. } => *rank,
            Factored::Normal { j, .. } => j.nrows(),
            Factored::Sparse { rows, .. } => rows.len(),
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
            Factored::Normal { j, chol } => {
                let bv = DVector::from_column_slice(b);
                let mut x = j.tr_mul(&chol.solve(&bv));
                // One step of iterative refinement against the squared condition number.
                let r = &bv - j * &x;
                x += j.tr_mul(&chol.solve(&r));
                x.as_slice().to_vec()
            }
            Factored::Sparse { normal, rows } => {
                let n = normal.n;
                let jt = |y: &[f64]| -> Vec<f64> {
                    let mut x = vec![0.0; n];
                    for (r, yr) in rows.iter().zip(y) {
                        for (body, g) in [(r.a, r.ja), (r.b, r.jb)] {
                            if let Some(c) = body.col() {
                                for d in 0..3 {
                                    x[c + d] += g[d] * yr;
                                }
                            }
                        }
                    }
                    x
                };
                let mut x = jt(&normal.solve(b));
                // One step of iterative refinement: x += Jᵀ (J Jᵀ)⁻¹ (b − J x).
                let r: Vec<f64> = rows.iter().zip(b).map(|(row, bi)| bi - row_dot(row, &x)).collect();
                let dx = jt(&normal.solve(&r));
                for (xi, d) in x.iter_mut().zip(dx) {
                    *xi += d;
                }
                x
            }
        }
    }
}

/// Φq row times a vector.
pub fn row_dot(r: &Row, x: &[f64]) -> f64 {
    let mut s = 0.0;
    for (b, g) in [(r.a, r.ja), (r.b, r.jb)] {
        if let Some(c) = b.col() {
            s += g[0] * x[c] + g[1] * x[c + 1] + g[2] * x[c + 2];
        }
    }
    s
}

/// The sparse matrix S = J W Jᵀ (W = diag of 3 weights per body: 1 for the kinematic
/// normal equations, M⁻¹ for the kinetic Schur complement) and its Cholesky factor.
///
/// Rows r and s of J couple only when they share a moving body, so S's pattern is known
/// from which bodies each row touches; it and Cholesky's symbolic analysis are computed
/// once, and each [`SparseNormal::factor`] only refills values and refactors.
///
/// Rows are factored in the order of the bodies they touch (lowest body first), not in
/// scene order: scenes list joints before drivers, and a driver row at the end that
/// couples to a row at the start would fill the whole factor. In body order a chain's S is
/// banded and the cost is linear in its length.
#[derive(Clone)]
pub struct SparseNormal {
    n: usize,
    m: usize,
    /// Bodies (a, b) of each row the pattern was built for.
    key: Vec<(usize, usize)>,
    pattern: nalgebra_sparse::pattern::SparsityPattern,
    values: Vec<f64>,
    /// (value index, row r, slot of the body in r, row s, slot in s, body column).
    terms: Vec<(usize, usize, u8, usize, u8, usize)>,
    /// Position of each row in the factored ordering.
    pos: Vec<usize>,
    chol: Option<CscCholesky<f64>>,
}

impl SparseNormal {
    /// Builds the pattern of J W Jᵀ for rows over `n` coordinates.
    pub fn new(rows: &[Row], n: usize) -> Self {
        let m = rows.len();
        let nb = n / 3;
        let mut touching: Vec<Vec<(usize, u8)>> = vec![Vec::new(); nb];
        for (r, row) in rows.iter().enumerate() {
            for (slot, body) in [(0u8, row.a), (1u8, row.b)] {
                if let Some(c) = body.col() {
                    touching[c / 3].push((r, slot));
                }
            }
        }
        // Ordering: by the lowest and then the highest moving body a row touches.
        let body_key = |row: &Row| {
            let a = row.a.col().unwrap_or(usize::MAX);
            let b = row.b.col().unwrap_or(usize::MAX);
            (a.min(b), if a.max(b) == usize::MAX { a.min(b) } else { a.max(b) })
        };
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by_key(|r| body_key(&rows[*r]));
        let mut pos = vec![0; m];
        for (k, r) in order.iter().enumerate() {
            pos[*r] = k;
        }
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); m];
        for t in &touching {
            for (r, _) in t {
                for (s, _) in t {
                    cols[pos[*s]].push(pos[*r]);
                }
            }
        }
        let mut offsets = Vec::with_capacity(m + 1);
        let mut indices = Vec::new();
        offsets.push(0);
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
            indices.extend_from_slice(c);
            offsets.push(indices.len());
        }
        let mut terms = Vec::new();
        for (b, t) in touching.iter().enumerate() {
            for (r, sr) in t {
                for (s, ss) in t {
                    let (ps, pr) = (pos[*s], pos[*r]);
                    let col = &indices[offsets[ps]..offsets[ps + 1]];
                    if let Ok(k) = col.binary_search(&pr) {
                        terms.push((offsets[ps] + k, *r, *sr, *s, *ss, 3 * b));
                    }
                }
            }
        }
        let nnz = indices.len();
        let pattern = nalgebra_sparse::pattern::SparsityPattern::try_from_offsets_and_indices(m, m, offsets, indices)
            .unwrap_or_else(|_| nalgebra_sparse::pattern::SparsityPattern::zeros(m, m));
        SparseNormal { n, m, key: rows.iter().map(|r| (r.a.0, r.b.0)).collect(), pattern, values: vec![0.0; nnz], terms, pos, chol: None }
    }

    /// True when `rows` touch the bodies this pattern was built for.
    pub fn fits(&self, rows: &[Row]) -> bool {
        rows.len() == self.m && rows.iter().zip(&self.key).all(|(r, k)| (r.a.0, r.b.0) == *k)
    }

    /// Fills S = J W Jᵀ from `rows` and factors it; false if it is not positive definite.
    pub fn factor(&mut self, rows: &[Row], w: &[[f64; 3]]) -> bool {
        if !self.fits(rows) {
            *self = SparseNormal::new(rows, self.n);
        }
        self.values.iter_mut().for_each(|v| *v = 0.0);
        for &(k, r, sr, s, ss, c) in &self.terms {
            let gr = if sr == 0 { &rows[r].ja } else { &rows[r].jb };
            let gs = if ss == 0 { &rows[s].ja } else { &rows[s].jb };
            let wb = &w[c / 3];
            self.values[k] += gr[0] * wb[0] * gs[0] + gr[1] * wb[1] * gs[1] + gr[2] * wb[2] * gs[2];
        }
        let ok = match &mut self.chol {
            Some(ch) => ch.refactor(&self.values).is_ok(),
            None => match CscMatrix::try_from_pattern_and_values(self.pattern.clone(), self.values.clone()) {
                Ok(mat) => match CscCholesky::factor(&mat) {
                    Ok(ch) => {
                        self.chol = Some(ch);
                        true
                    }
                    Err(_) => false,
                },
                Err(_) => false,
            },
        };
        if !ok {
            self.chol = None;
            return false;
        }
        // Reject a numerically singular S: its pivots are squares of J's scale.
        let l = match &self.chol {
            Some(ch) => ch.l(),
            None => return false,
        };
        let (mut dmin, mut dmax) = (f64::INFINITY, 0.0f64);
        for c in 0..l.ncols() {
            let col = l.col(c);
            if let Some(pos) = col.row_indices().iter().position(|r| *r == c) {
                let d = col.values()[pos].abs();
                dmin = dmin.min(d);
                dmax = dmax.max(d);
            }
        }
        dmin.is_finite() && dmin > RANK_TOL.sqrt() * dmax
    }

    /// Solves S y = b with the last factorization.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let Some(ch) = &self.chol else { return vec![0.0; b.len()] };
        let mut x = DMatrix::zeros(b.len(), 1);
        for (r, v) in b.iter().enumerate() {
            x[self.pos[r]] = *v;
        }
        ch.solve_mut(&mut x);
        (0..b.len()).map(|r| x[self.pos[r]]).collect()
    }
}

