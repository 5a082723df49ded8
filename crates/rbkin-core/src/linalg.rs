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
    Sparse { normal: Box<SparseNormal>, rows: Vec<Row> },
}

/// Writes constraint row `row`'s Jacobian blocks into the augmented matrix `a` at row
/// `at` and, transposed, at column `at` (the [M Φqᵀ; Φq 0] pattern of every solve).
pub fn put_row(a: &mut DMatrix<f64>, at: usize, row: &Row) {
    for (body, g) in [(row.a, row.ja), (row.b, row.jb)] {
        if let Some(c) = body.col() {
            for d in 0..3 {
                a[(at, c + d)] += g[d];
                a[(c + d, at)] += g[d];
            }
        }
    }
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

/// An orthonormal basis of the null space {x : A x = 0}, as columns (none where A has full
/// column rank). From the SVD of A padded with zero rows to at least as many rows as
/// columns, so that every right singular vector is there; a singular value at or below
/// [`RANK_TOL`] times the largest counts as zero.
pub fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let (r, c) = a.shape();
    if c == 0 {
        return DMatrix::zeros(0, 0);
    }
    let mut p = DMatrix::zeros(r.max(c), c);
    p.view_mut((0, 0), (r, c)).copy_from(a);
    let svd = p.svd(false, true);
    let Some(vt) = svd.v_t else { return DMatrix::zeros(c, 0) };
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let tol = RANK_TOL * smax.max(1e-300);
    let null: Vec<usize> = (0..c).filter(|k| !(svd.singular_values[*k] > tol)).collect();
    let mut n = DMatrix::zeros(c, null.len());
    for (j, k) in null.iter().enumerate() {
        n.set_column(j, &vt.row(*k).transpose());
    }
    n
}

/// The rows of A that are linearly independent of the rows before them, in order (a row
/// basis that keeps the earliest rows): Gram–Schmidt, each residual orthogonalized twice,
/// and a row whose residual is at most 1e-9 of its own norm counts as dependent (a zero
/// row always does).
pub fn independent_rows(a: &DMatrix<f64>) -> Vec<usize> {
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut keep = Vec::new();
    for k in 0..a.nrows() {
        let row = a.row(k).transpose();
        let norm = row.norm();
        if !(norm > 0.0) {
            continue;
        }
        let mut v = row;
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&v);
                v.axpy(-d, b, 1.0);
            }
        }
        let left = v.norm();
        if left > 1e-9 * norm {
            basis.push(v / left);
            keep.push(k);
        }
    }
    keep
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
                return Factored::Sparse { normal: Box::new(normal), rows: rows.to_vec() };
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
#[inline]
pub fn row_dot(r: &Row, x: &[f64]) -> f64 {
    let mut s = 0.0;
    for (b, g) in [(r.a, &r.ja), (r.b, &r.jb)] {
        if let Some(c) = b.col() {
            let x = &x[c..c + 3];
            s += g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
        }
    }
    s
}

/// x += s Φqᵀ μ: the rows' transposes times a vector (the companion of [`row_dot`]).
#[inline]
pub fn add_rows_t(rows: &[Row], mu: &[f64], s: f64, x: &mut [f64]) {
    for (r, m) in rows.iter().zip(mu) {
        add_row_t(r, s * m, x);
    }
}

/// x += f rᵀ for one row r.
#[inline(always)]
pub fn add_row_t(r: &Row, f: f64, x: &mut [f64]) {
    for (b, g) in [(r.a, &r.ja), (r.b, &r.jb)] {
        if let Some(c) = b.col() {
            let x = &mut x[c..c + 3];
            x[0] += g[0] * f;
            x[1] += g[1] * f;
            x[2] += g[2] * f;
        }
    }
}

/// x += s M⁻¹ Φqᵀ μ, with `w` the weights 1 / M of each moving body (body k + 1 at
/// `w[k]`).
#[inline]
pub fn add_weighted_rows_t(rows: &[Row], mu: &[f64], w: &[[f64; 3]], s: f64, x: &mut [f64]) {
    for (r, m) in rows.iter().zip(mu) {
        let f = s * m;
        for (b, g) in [(r.a, &r.ja), (r.b, &r.jb)] {
            if let Some(c) = b.col() {
                let (x, wk) = (&mut x[c..c + 3], &w[c / 3]);
                x[0] += wk[0] * g[0] * f;
                x[1] += wk[1] * g[1] * f;
                x[2] += wk[2] * g[2] * f;
            }
        }
    }
}

/// The rows in body order (by the lowest, then the highest moving body a row touches), so
/// a chain's matrix is banded: the place of each row.
fn body_places(rows: &[Row]) -> Vec<usize> {
    let body_key = |row: &Row| {
        let a = row.a.col().unwrap_or(usize::MAX);
        let b = row.b.col().unwrap_or(usize::MAX);
        (a.min(b), if a.max(b) == usize::MAX { a.min(b) } else { a.max(b) })
    };
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by_key(|r| body_key(&rows[*r]));
    let mut pos = vec![0; rows.len()];
    for (k, r) in order.iter().enumerate() {
        pos[*r] = k;
    }
    pos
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
        let pos = body_places(rows);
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

/// A 2 × 2 block, row-major: [a b; c d].
type Block = [f64; 4];

/// One body's share of a block of S = A W Bᵀ, from the gradient blocks `g` (into `gw`) of
/// rows 0 and 1 of the block row and of the block column on it: entry (i, j) is
/// a_i · W b_j (see [`Envelope`]'s `shared1`).
#[inline(always)]
fn share(gw: &[[f64; 6]], g: &[u32; 4]) -> Block {
    let (x0, x1, y0, y1) = (&gw[g[0] as usize], &gw[g[1] as usize], &gw[g[2] as usize], &gw[g[3] as usize]);
    let dot = |a: &[f64; 6], b: &[f64; 6]| a[0] * b[3] + a[1] * b[4] + a[2] * b[5];
    [dot(x0, y0), dot(x0, y1), dot(x1, y0), dot(x1, y1)]
}

#[inline(always)]
fn block_mul(a: &Block, b: &Block) -> Block {
    [a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3], a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3]]
}

#[inline(always)]
fn block_sub_mul(s: &Block, a: &Block, b: &Block) -> Block {
    let p = block_mul(a, b);
    [s[0] - p[0], s[1] - p[1], s[2] - p[2], s[3] - p[3]]
}

#[inline(always)]
fn block_apply(a: &Block, x: [f64; 2]) -> [f64; 2] {
    [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]]
}

/// The twisted factorization's downward step on block row i (at `si` in the envelope),
/// coupled with the row above whose pivot inverse is `pinv`: stores L_i = C_i P⁻¹ over C_i
/// and E_{i−1} = P⁻¹ B_{i−1}, and returns d − L_i B_{i−1} (see [`Envelope::factor_filled`]).
#[inline(always)]
fn eliminate_above(lo: &mut [Block], up: &[Block], ediv: &mut [Block], i: usize, si: usize, pinv: &Block, d: Block) -> Block {
    ediv[i - 1] = block_mul(pinv, &up[si]);
    let l = block_mul(&lo[si], pinv);
    lo[si] = l;
    block_sub_mul(&d, &l, &up[si])
}

/// Its upward step on a block row coupled with the row below (whose blocks C and B sit at
/// `s1`, with pivot inverse `qinv`): stores F = Q⁻¹ C over C and M = B Q⁻¹ over B, and
/// returns d − B F.
#[inline(always)]
fn eliminate_below(lo: &mut [Block], up: &mut [Block], s1: usize, qinv: &Block, d: Block) -> Block {
    let f = block_mul(qinv, &lo[s1]);
    lo[s1] = f;
    let d = block_sub_mul(&d, &up[s1], &f);
    up[s1] = block_mul(&up[s1], qinv);
    d
}

/// a − m v.
#[inline(always)]
fn sub(a: [f64; 2], m: &Block, v: [f64; 2]) -> [f64; 2] {
    let p = block_apply(m, v);
    [a[0] - p[0], a[1] - p[1]]
}

/// What the twisted substitution passes do at each block row besides solving
/// (`Envelope::twisted_passes`): form its right-hand side from the vector being solved as
/// the inward passes reach it, and take its solution as the outward passes find it.
trait Rows {
    fn rhs(&self, i: usize, v: &[f64]) -> [f64; 2];
    fn done(&mut self, i: usize, y: [f64; 2]);
}

/// Block rows from which [`Envelope::solve_between`] does its products inside the
/// substitution passes; below, the three steps one after the other are faster (measured
/// on the four-bar and the 8-link chain: BENCHMARKS.md).
const FUSED_BLOCKS: usize = 16;

/// Row r's product with A, from [`Envelope`]'s gradient blocks `gw` and their bodies.
#[inline(always)]
fn gw_dot(gw: &[[f64; 6]], body: &[u32], r: usize, x: &[f64]) -> f64 {
    let mut d = 0.0;
    for (g, &b) in gw[2 * r..2 * r + 2].iter().zip(&body[2 * r..2 * r + 2]) {
        if b != 0 {
            let x = &x[3 * (b as usize - 1)..3 * b as usize];
            d += g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
        }
    }
    d
}

/// x += f W bᵣ for row r of B (the companion of [`gw_dot`]).
#[inline(always)]
fn gw_scatter(gw: &[[f64; 6]], body: &[u32], r: usize, f: f64, x: &mut [f64]) {
    for (g, &b) in gw[2 * r..2 * r + 2].iter().zip(&body[2 * r..2 * r + 2]) {
        if b != 0 {
            let x = &mut x[3 * (b as usize - 1)..3 * b as usize];
            x[0] += g[3] * f;
            x[1] += g[4] * f;
            x[2] += g[5] * f;
        }
    }
}

/// S = A W Bᵀ (W = diag of 3 weights per body; B = A for the symmetric J W Jᵀ) in block
/// envelope (skyline) storage, with its LU factors computed in place: the allocation-free
/// solver of the simulation's hot path, for systems of any size.
///
/// Rows are ordered as in [`SparseNormal`] (by the lowest, then the highest moving body
/// they touch) and grouped in pairs, so a chain's S is block tridiagonal (each pin's two
/// rows are one block, coupled with its neighbours' only) and the factorization costs O(m)
/// with a band of a few blocks; a closed loop adds a short profile. Block row I of the
/// factors stores blocks `first[I] ..= I`; LU fills only inside that envelope, so the
/// storage, the pattern and the list of products that fill S are computed once, and every
/// factorization only refills values and refactors. An odd row count is padded with a
/// row of its own (S = 1 on its diagonal, 0 elsewhere), which changes nothing else.
///
/// Why 2 × 2 blocks rather than single entries: a factorization or substitution is a chain
/// of dependent operations, one pivot after the other, and its length sets the time. With
/// blocks the chain takes one step per pair of rows, each a few products held in
/// registers, instead of one per row through memory, and the loops run over blocks whose
/// count per row is the same for every row of a chain, so their branches are predictable.
/// Where every block row couples at most with the one before (`tridiagonal`: a chain, any
/// serial mechanism), the factorization is *twisted*: it eliminates from both ends at once
/// and meets in the middle block row, so that its chain of dependent operations, and each
/// substitution's, is two independent chains of half the length, which the processor runs
/// side by side; each carries its last pivot's inverse, or its last result, in registers
/// to the next row ([`Envelope::factor_filled`] has the formulas; the costs of each
/// way are in BENCHMARKS.md, `cargo bench -p rbkin-core --bench envelope`).
///
/// The block LU's pivots are exactly those of the scalar LU (S_II's own LU has pivots
/// p₀ = U_II[0,0] and p₁ = det U_II / p₀), so the singularity tests are the scalar ones: for
/// the symmetric J W Jᵀ (see [`Envelope::factor`]) every pivot must be positive (a
/// symmetric matrix is positive definite exactly when its LU pivots are), and √p_min ≥
/// √RANK_TOL √p_max, as for a Cholesky factor's diagonal. The twisted factorization's
/// pivot blocks are Schur complements of S too (of its leading rows, of its trailing
/// rows, and at the twist of both), so the same tests hold for them.
#[derive(Clone, Debug)]
pub struct Envelope {
    m: usize,
    /// Blocks (rows padded to an even count, in pairs).
    nb: usize,
    /// Bodies (a, b) of each row the pattern was built for.
    key: Vec<(usize, usize)>,
    /// Position of each row in the factored ordering (row 2 I + i is row i of block I).
    pos: Vec<usize>,
    /// True when that ordering is the rows' own and the count is even, so a right-hand
    /// side is solved in place.
    in_place: bool,
    /// True when every block row couples at most with the one before it.
    tridiagonal: bool,
    /// First stored block column of each block row.
    first: Vec<usize>,
    /// Index of block (I, first[I]) in each half of `vals`.
    start: Vec<usize>,
    /// The factors, `len` blocks each and a spare one: L below the diagonal (L_IJ at the
    /// index of (I, J); its unit diagonal is not stored), then U above and on the diagonal
    /// (U_JI, J ≤ I, at `len` + the index of (I, J)); where `tridiagonal`, the twisted
    /// factors in the same places (see [`Envelope::factor_filled`]).
    vals: Vec<Block>,
    len: usize,
    /// U_II⁻¹ of each block row (where `tridiagonal`: the inverse of its pivot block P, Q
    /// or T, see [`Envelope::factor_filled`]).
    dinv: Vec<Block>,
    /// Where `tridiagonal`: P_I⁻¹ B_I (see [`Envelope::factor_filled`]) of each block row I
    /// above the twist that is coupled with the next, for the outward substitution.
    ediv: Vec<Block>,
    /// How S is filled: every block S_IJ (I ≠ J: both S_IJ and S_JI) of two block rows
    /// whose rows share a body is a sum over the shared bodies of products of the rows'
    /// gradients on them, entry (i, j) = a_i · W b_j for rows i of I and j of J. Each
    /// entry here is (index of the block in `vals`, and per shared body the gradient
    /// blocks of rows 0 and 1 of I, then of J), for S_IJ; S_JI's is the same with I and J
    /// swapped. `shared1` holds the blocks with one shared body (a chain's neighbouring
    /// pins), `shared2` those with two (a pin's own rows): each block is set by one
    /// entry, so the fill has no chain of additions through memory. Blocks sharing more
    /// than two bodies (rare: two pairs of rows on four bodies) add the rest from
    /// `shared_more`. Gradient block 2 r + slot is row r's on its first (slot 0) or second
    /// body; block 2 m is zero, and stands in for a row that does not touch the body (or
    /// the padding row). `shared1_upper` holds the S_JI of `shared1`'s blocks S_IJ below
    /// the diagonal (S_JI at `len` + the index of S_IJ): for the symmetric J W Jᵀ,
    /// S_JI = S_IJᵀ is copied instead of computed.
    shared1: Vec<(u32, [u32; 4])>,
    shared1_upper: Vec<(u32, [u32; 4])>,
    shared2: Vec<(u32, [[u32; 4]; 2])>,
    shared_more: Vec<(u32, [u32; 4])>,
    /// Blocks of `vals` inside the envelope that no entry fills (zero in S).
    zeros: Vec<u32>,
    /// Body of each block (0 for the ground, which has no block entries).
    block_body: Vec<u32>,
    /// Per block: g of A's row in 0..3 and W g of B's row in 3..6 (one lookup gives both).
    gw: Vec<[f64; 6]>,
    work: Vec<f64>,
    ok: bool,
}

impl Envelope {
    /// Builds the envelope of J W Jᵀ for `rows`.
    pub fn new(rows: &[Row]) -> Self {
        let m = rows.len();
        let nb = m.div_ceil(2);
        let pos = body_places(rows);
        let nbody = rows.iter().flat_map(|r| [r.a.0, r.b.0]).max().unwrap_or(0) + 1;
        let mut touching: Vec<Vec<(usize, u8)>> = vec![Vec::new(); nbody];
        for (r, row) in rows.iter().enumerate() {
            for (slot, body) in [(0u8, row.a), (1u8, row.b)] {
                if body.col().is_some() {
                    touching[body.0].push((r, slot));
                }
            }
        }
        let mut first: Vec<usize> = (0..nb).collect();
        for t in &touching {
            for (r, _) in t {
                for (s, _) in t {
                    let (br, bs) = (pos[*r] / 2, pos[*s] / 2);
                    if bs < br {
                        first[br] = first[br].min(bs);
                    }
                }
            }
        }
        let mut start = Vec::with_capacity(nb + 1);
        let mut len = 0;
        for (i, f) in first.iter().enumerate() {
            start.push(len);
            len += i - f + 1;
        }
        start.push(len);
        let spare = 2 * len;
        // The row at each position (none for the padding).
        let mut at_pos = vec![usize::MAX; 2 * nb];
        for (r, p) in pos.iter().enumerate() {
            at_pos[*p] = r;
        }
        let zero = (2 * m) as u32;
        // Row r's gradient block on body b.
        let grad = |r: usize, b: usize| -> u32 {
            if r == usize::MAX {
                return zero;
            }
            match (rows[r].a.0 == b, rows[r].b.0 == b) {
                (true, _) => (2 * r) as u32,
                (_, true) => (2 * r + 1) as u32,
                _ => zero,
            }
        };
        // (I, J, body) for every pair of block rows I ≥ J with a body in common, sorted, so
        // that each pair's bodies follow one another.
        let mut shared: Vec<(usize, usize, usize)> = Vec::new();
        for (b, t) in touching.iter().enumerate() {
            for (r, _) in t {
                for (s, _) in t {
                    let (bi, bj) = (pos[*r] / 2, pos[*s] / 2);
                    if bj <= bi {
                        shared.push((bi, bj, b));
                    }
                }
            }
        }
        shared.sort_unstable();
        shared.dedup();
        let mut filled = vec![false; spare];
        let (mut shared1, mut shared2, mut shared_more) = (Vec::new(), Vec::new(), Vec::new());
        let mut shared1_upper = Vec::new();
        for pair in shared.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            let (bi, bj) = (pair[0].0, pair[0].1);
            let at = start[bi] + bj - first[bi];
            filled[at] = true;
            filled[len + at] = true;
            // S_IJ (the diagonal block U_II's start when I = J), then S_JI for I ≠ J.
            let blocks = [(if bi > bj { at } else { len + at }, bi, bj), (len + at, bj, bi)];
            for &(dest, x, y) in &blocks[..if bi > bj { 2 } else { 1 }] {
                let g = |b: usize| [grad(at_pos[2 * x], b), grad(at_pos[2 * x + 1], b), grad(at_pos[2 * y], b), grad(at_pos[2 * y + 1], b)];
                let dest = dest as u32;
                if let [one] = pair {
                    if x < y {
                        shared1_upper.push((dest, g(one.2)));
                    } else {
                        shared1.push((dest, g(one.2)));
                    }
                } else {
                    shared2.push((dest, [g(pair[0].2), g(pair[1].2)]));
                    shared_more.extend(pair[2..].iter().map(|p| (dest, g(p.2))));
                }
            }
        }
        let zeros = (0..spare).filter(|k| !filled[*k]).map(|k| k as u32).collect();
        let block_body = rows.iter().flat_map(|r| [r.a.0 as u32, r.b.0 as u32]).collect();
        Envelope {
            m,
            nb,
            key: rows.iter().map(|r| (r.a.0, r.b.0)).collect(),
            in_place: m % 2 != 1 && pos.iter().enumerate().all(|(r, p)| r == *p),
            tridiagonal: first.iter().enumerate().all(|(i, f)| *f + 1 >= i),
            pos,
            first,
            start,
            vals: vec![[0.0; 4]; 2 * len + 1],
            len,
            dinv: vec![[0.0; 4]; nb],
            ediv: vec![[0.0; 4]; nb],
            shared1,
            shared1_upper,
            shared2,
            shared_more,
            zeros,
            block_body,
            gw: vec![[0.0; 6]; 2 * m + 1],
            work: vec![0.0; 2 * nb],
            ok: false,
        }
    }

    /// True when `rows` touch the bodies this envelope was built for.
    pub fn fits(&self, rows: &[Row]) -> bool {
        rows.len() == self.m && rows.iter().zip(&self.key).all(|(r, k)| (r.a.0, r.b.0) == *k)
    }

    /// Fills S = J W Jᵀ (`w[k]`: the weights of body k + 1, the first moving body) and
    /// factors it; false if it is not (numerically) positive definite, with the same test
    /// as [`SparseNormal::factor`]. Solve with [`Envelope::solve_mut`].
    pub fn factor(&mut self, rows: &[Row], w: &[[f64; 3]]) -> bool {
        if !self.fits(rows) {
            *self = Envelope::new(rows);
        }
        self.fill_blocks(rows, rows, w);
        self.ok = self.factor_filled(true);
        self.ok
    }

    /// Per block of row r on its first (slot 0) or second body: `gw[..3]` = the block of
    /// `left[r]`, `gw[3..]` = W times the block of `right[r]` (zero on the ground).
    #[inline(always)]
    fn fill_blocks(&mut self, left: &[Row], right: &[Row], w: &[[f64; 3]]) {
        let blocks = self.gw.chunks_exact_mut(2).zip(self.block_body.chunks_exact(2));
        for ((a, b), (gw, body)) in left.iter().zip(right).zip(blocks) {
            for ((g, &body), (ja, jb)) in gw.iter_mut().zip(body).zip([(&a.ja, &b.ja), (&a.jb, &b.jb)]) {
                *g = match body {
                    0 => [ja[0], ja[1], ja[2], 0.0, 0.0, 0.0],
                    body => {
                        let wb = &w[body as usize - 1];
                        [ja[0], ja[1], ja[2], wb[0] * jb[0], wb[1] * jb[1], wb[2] * jb[2]]
                    }
                };
            }
        }
    }

    /// Fills the unsymmetric S = A W Bᵀ, where the rows of A (`left`) and B (`right`) touch
    /// the same bodies as the rows the envelope was built for, and factors it as L U (L
    /// unit lower) without pivoting, inside the same envelope; false if a pivot is
    /// (numerically) zero. For A close to B, S is close to the positive definite A W Aᵀ,
    /// so no pivoting is needed. Solve with [`Envelope::solve_lu_mut`].
    pub fn factor_lu(&mut self, left: &[Row], right: &[Row], w: &[[f64; 3]]) -> bool {
        if !self.fits(left) || !self.fits(right) {
            *self = Envelope::new(left);
            if !self.fits(right) {
                return false;
            }
        }
        self.fill_blocks(left, right, w);
        self.ok = self.factor_filled(false);
        self.ok
    }

    /// S from the blocks `gw` (S(r, s) = a_r · W b_s summed over shared bodies), then its
    /// block LU; the pivot test of a positive definite S when `definite`.
    fn factor_filled(&mut self, definite: bool) -> bool {
        let len = self.len;
        let gw = &self.gw;
        let vals = &mut self.vals;
        for (dest, g) in &self.shared1 {
            vals[*dest as usize] = share(gw, g);
        }
        if definite {
            // S is symmetric: its blocks above the diagonal are those below, transposed.
            for &(u, _) in &self.shared1_upper {
                let b = vals[u as usize - len];
                vals[u as usize] = [b[0], b[2], b[1], b[3]];
            }
        } else {
            for (dest, g) in &self.shared1_upper {
                vals[*dest as usize] = share(gw, g);
            }
        }
        for (dest, [g1, g2]) in &self.shared2 {
            let (a, b) = (share(gw, g1), share(gw, g2));
            vals[*dest as usize] = [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]];
        }
        for (dest, g) in &self.shared_more {
            let a = share(gw, g);
            for (v, a) in vals[*dest as usize].iter_mut().zip(a) {
                *v += a;
            }
        }
        for &k in &self.zeros {
            vals[k as usize] = [0.0; 4];
        }
        if self.m % 2 == 1 {
            // The padding row: 1 on the diagonal of the last block.
            vals[len + self.start[self.nb] - 1][3] = 1.0;
        }
        let (lo, up) = self.vals.split_at_mut(len);
        // The scalar pivots of U_II against the test, and U_II⁻¹. The second pivot
        // p₁ = det / p₀ is kept as its reciprocal p₀ / det = p₀ · (1 / det), from the inverse
        // the factorization needs anyway, so that a block costs one division, not two (the
        // divisions are the longest links of the factorization's chain of dependent
        // operations). The padding row's pivot is 1 and takes no part in the test.
        let (mut p0min, mut p0max) = (f64::INFINITY, 0.0f64);
        let (mut r1min, mut r1max) = (f64::INFINITY, 0.0f64);
        let padded = self.m % 2 == 1;
        let nb = self.nb;
        let mut pivot = |i: usize, d: &Block| -> Option<Block> {
            let (p0, det) = (d[0], d[0] * d[3] - d[1] * d[2]);
            let inv = 1.0 / det;
            // With p₀ > 0, p₁ > 0 exactly when det > 0.
            let ok = if definite { p0 > 0.0 && det > 0.0 } else { p0 != 0.0 && det != 0.0 };
            if !(ok && p0.is_finite() && det.is_finite() && inv.is_finite()) {
                return None;
            }
            // (Plain comparisons: every value here is finite.)
            let a0 = p0.abs();
            if a0 < p0min {
                p0min = a0;
            }
            if a0 > p0max {
                p0max = a0;
            }
            if !(padded && i + 1 == nb) {
                let r1 = (p0 * inv).abs();
                if r1 < r1min {
                    r1min = r1;
                }
                if r1 > r1max {
                    r1max = r1;
                }
            }
            Some([d[3] * inv, -d[1] * inv, -d[2] * inv, d[0] * inv])
        };
        if self.tridiagonal {
            // A twisted factorization: block rows 0..k are eliminated downwards (the block LU),
            // rows nb−1 down to k+1 upwards, and the two meet at row k = nb/2. Each chain of
            // pivots (a block product, a determinant and its division a row) is half as
            // long, and the two are independent, so the processor runs them side by side.
            // With C_i = S_{i,i−1} and B_i = S_{i,i+1} (zero where a row does not couple
            // with its neighbour):
            //
            //   downwards  P_i = S_ii − C_i P_{i−1}⁻¹ B_{i−1},   L_i = C_i P_{i−1}⁻¹,
            //              E_{i−1} = P_{i−1}⁻¹ B_{i−1}                       (i < k)
            //   upwards    Q_i = S_ii − B_i Q_{i+1}⁻¹ C_{i+1},   M_i = B_i Q_{i+1}⁻¹,
            //              F_{i+1} = Q_{i+1}⁻¹ C_{i+1}                       (i > k)
            //   twist      T_k = S_kk − C_k P_{k−1}⁻¹ B_{k−1} − B_k Q_{k+1}⁻¹ C_{k+1}.
            //
            // L_i is stored over C_i and F_i over C_i, M_i over B_i; E in `ediv`; the
            // inverses of P, Q and T in `dinv`. S is regular (for the symmetric S:
            // positive definite) exactly when every P, Q and T is, and their scalar
            // pivots take the singularity test.
            let (first, start) = (&self.first, &self.start);
            let coupled = |i: usize| first[i] < i;
            let diag = |i: usize| start[i] + coupled(i) as usize;
            let k = nb / 2;
            let (mut pinv, mut qinv) = ([0.0; 4], [0.0; 4]);
            for t in 0..k.max(nb.saturating_sub(k + 1)) {
                if t < k {
                    let (i, si) = (t, start[t]);
                    let mut d = up[diag(i)];
                    if coupled(i) {
                        d = eliminate_above(lo, up, &mut self.ediv, i, si, &pinv, d);
                        up[si + 1] = d;
                    }
                    let Some(inv) = pivot(i, &d) else { return false };
                    self.dinv[i] = inv;
                    pinv = inv;
                }
                if t + k + 1 < nb {
                    let i = nb - 1 - t;
                    let mut d = up[diag(i)];
                    if i + 1 < nb && coupled(i + 1) {
                        d = eliminate_below(lo, up, start[i + 1], &qinv, d);
                        up[diag(i)] = d;
                    }
                    let Some(inv) = pivot(i, &d) else { return false };
                    self.dinv[i] = inv;
                    qinv = inv;
                }
            }
            if nb > 0 {
                let mut d = up[diag(k)];
                if coupled(k) {
                    d = eliminate_above(lo, up, &mut self.ediv, k, start[k], &pinv, d);
                }
                if k + 1 < nb && coupled(k + 1) {
                    d = eliminate_below(lo, up, start[k + 1], &qinv, d);
                }
                up[diag(k)] = d;
                let Some(inv) = pivot(k, &d) else { return false };
                self.dinv[k] = inv;
            }
        } else {
            for i in 0..self.nb {
                let (fi, si) = (self.first[i], self.start[i]);
                for j in fi..i {
                    let (fj, sj) = (self.first[j], self.start[j]);
                    let (mut l, mut u) = (lo[si + j - fi], up[si + j - fi]);
                    for k in fi.max(fj)..j {
                        l = block_sub_mul(&l, &lo[si + k - fi], &up[sj + k - fj]);
                        u = block_sub_mul(&u, &lo[sj + k - fj], &up[si + k - fi]);
                    }
                    lo[si + j - fi] = block_mul(&l, &self.dinv[j]);
                    up[si + j - fi] = u;
                }
                let mut d = up[si + i - fi];
                for k in fi..i {
                    d = block_sub_mul(&d, &lo[si + k - fi], &up[si + k - fi]);
                }
                up[si + i - fi] = d;
                let Some(inv) = pivot(i, &d) else { return false };
                self.dinv[i] = inv;
            }
        }
        // Reject a numerically singular S: its pivots are squares of J's scale (for the
        // definite S, the scalar test on a Cholesky factor's diagonal √p).
        let pmin = p0min.min(1.0 / r1max);
        let pmax = p0max.max(1.0 / r1min);
        self.m == 0 || if definite { pmin.sqrt() > RANK_TOL.sqrt() * pmax.sqrt() } else { pmin > RANK_TOL * pmax }
    }

    /// Solves S y = b in place with the last [`Envelope::factor_lu`].
    pub fn solve_lu_mut(&mut self, b: &mut [f64]) {
        self.substitute(b);
    }

    /// Three steps with the last factorization at once, s = ±1: b ← S⁻¹ (b + s A x), then
    /// x ← x − s W Bᵀ b (the same as [`Envelope::add_left_dot`] with scale s,
    /// [`Envelope::solve_lu_mut`] or [`Envelope::solve_mut`], and
    /// [`Envelope::add_right_weighted_t`] with −s): a Newton update (s = −1), or a
    /// projection on the rows (s = 1). Where the rows are solved in place and S is block
    /// tridiagonal (a chain), the products with A and B are done inside the two
    /// substitution passes, row by row, so that the processor does them while each pass's
    /// chain of dependent operations is under way.
    #[inline]
    pub fn solve_between(&mut self, x: &mut [f64], s: f64, b: &mut [f64]) {
        if self.in_place && self.tridiagonal && self.nb >= FUSED_BLOCKS {
            self.solve_between_chain(x, s, b);
        } else {
            self.add_left_dot(x, s, b);
            self.substitute(b);
            self.add_right_weighted_t(b, -s, x);
        }
    }

    /// [`Envelope::solve_between`] on a chain (rows in place, S block tridiagonal): each
    /// block row's right-hand side b + s A x is formed as the inward passes reach it, and
    /// its −s W Bᵀ y added to x as the outward passes find y.
    fn solve_between_chain(&self, x: &mut [f64], s: f64, b: &mut [f64]) {
        struct Between<'a> {
            x: &'a mut [f64],
            gw: &'a [[f64; 6]],
            body: &'a [u32],
            s: f64,
        }
        impl Rows for Between<'_> {
            #[inline(always)]
            fn rhs(&self, i: usize, b: &[f64]) -> [f64; 2] {
                [b[2 * i] + self.s * gw_dot(self.gw, self.body, 2 * i, self.x), b[2 * i + 1] + self.s * gw_dot(self.gw, self.body, 2 * i + 1, self.x)]
            }
            #[inline(always)]
            fn done(&mut self, i: usize, y: [f64; 2]) {
                gw_scatter(self.gw, self.body, 2 * i, -self.s * y[0], self.x);
                gw_scatter(self.gw, self.body, 2 * i + 1, -self.s * y[1], self.x);
            }
        }
        self.twisted_passes(b, &mut Between { x, gw: &self.gw, body: &self.block_body, s });
    }

    /// The twisted substitution on v (in the factored ordering, padded to whole blocks)
    /// with the factors of [`Envelope::factor_filled`]: inwards from both ends to the twist
    /// row k = nb/2, z_i = v_i − L_i z_{i−1} above it and w_i = v_i − M_i w_{i+1} below it
    /// (each stored as P⁻¹ z or Q⁻¹ w), then outwards, y_i = P_i⁻¹ z_i − E_i y_{i+1} above
    /// and y_i = Q_i⁻¹ w_i − F_i y_{i−1} below: each pass two independent chains of one
    /// block product a row. `rows.rhs` gives each block row's right-hand side when the
    /// inward passes reach it (before any `done`), and `rows.done` receives its solution
    /// when the outward passes find it.
    #[inline(always)]
    fn twisted_passes(&self, v: &mut [f64], rows: &mut impl Rows) {
        let nb = self.nb;
        if nb == 0 {
            return;
        }
        let (lo, up) = self.vals.split_at(self.len);
        let (first, start) = (&self.first, &self.start);
        let coupled = |i: usize| first[i] < i;
        let k = nb / 2;
        let (mut z, mut w) = ([0.0; 2], [0.0; 2]);
        for t in 0..k.max(nb - k - 1) {
            if t < k {
                let i = t;
                let mut a = rows.rhs(i, v);
                if coupled(i) {
                    a = sub(a, &lo[start[i]], z);
                }
                z = a;
                v[2 * i..2 * i + 2].copy_from_slice(&block_apply(&self.dinv[i], a));
            }
            if t + k + 1 < nb {
                let i = nb - 1 - t;
                let mut a = rows.rhs(i, v);
                if i + 1 < nb && coupled(i + 1) {
                    a = sub(a, &up[start[i + 1]], w);
                }
                w = a;
                v[2 * i..2 * i + 2].copy_from_slice(&block_apply(&self.dinv[i], a));
            }
        }
        // The twist row: y_k = T_k⁻¹ (v_k − L_k z_{k−1} − M_k w_{k+1}).
        let mut a = rows.rhs(k, v);
        if coupled(k) {
            a = sub(a, &lo[start[k]], z);
        }
        if k + 1 < nb && coupled(k + 1) {
            a = sub(a, &up[start[k + 1]], w);
        }
        let yk = block_apply(&self.dinv[k], a);
        v[2 * k..2 * k + 2].copy_from_slice(&yk);
        rows.done(k, yk);
        let (mut above, mut below) = (yk, yk);
        for t in 0..k.max(nb - k - 1) {
            if t < k {
                let i = k - 1 - t;
                let mut y = [v[2 * i], v[2 * i + 1]];
                if coupled(i + 1) {
                    y = sub(y, &self.ediv[i], above);
                }
                above = y;
                v[2 * i..2 * i + 2].copy_from_slice(&y);
                rows.done(i, y);
            }
            if t + k + 1 < nb {
                let i = k + 1 + t;
                let mut y = [v[2 * i], v[2 * i + 1]];
                if coupled(i) {
                    y = sub(y, &lo[start[i]], below);
                }
                below = y;
                v[2 * i..2 * i + 2].copy_from_slice(&y);
                rows.done(i, y);
            }
        }
    }

    /// For each row r of the last factorization: y_r += scale a_r · x, with a_r the row of A
    /// (`left`, or the rows of [`Envelope::factor`]) it was filled from (x indexed by
    /// coordinate).
    pub fn add_left_dot(&self, x: &[f64], scale: f64, y: &mut [f64]) {
        let blocks = self.gw.chunks_exact(2).zip(self.block_body.chunks_exact(2));
        for (yr, (g, body)) in y.iter_mut().zip(blocks) {
            let mut s = 0.0;
            for (g, &body) in g.iter().zip(body) {
                if body != 0 {
                    let c = 3 * (body as usize - 1);
                    let x = &x[c..c + 3];
                    s += g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
                }
            }
            *yr += scale * s;
        }
    }

    /// x += s W Bᵀ μ with W and the rows of B (`right`, or the rows of
    /// [`Envelope::factor`]) of the last factorization (x indexed by coordinate).
    pub fn add_right_weighted_t(&self, mu: &[f64], s: f64, x: &mut [f64]) {
        let blocks = self.gw.chunks_exact(2).zip(self.block_body.chunks_exact(2));
        for (m, (g, body)) in mu.iter().zip(blocks) {
            let f = s * m;
            for (g, &body) in g.iter().zip(body) {
                if body != 0 {
                    let c = 3 * (body as usize - 1);
                    let x = &mut x[c..c + 3];
                    x[0] += g[3] * f;
                    x[1] += g[4] * f;
                    x[2] += g[5] * f;
                }
            }
        }
    }

    /// True after a successful [`Envelope::factor`].
    pub fn is_factored(&self) -> bool {
        self.ok
    }

    /// Solves S y = b in place with the last factorization.
    pub fn solve_mut(&mut self, b: &mut [f64]) {
        self.substitute(b);
    }

    /// Forward and back substitution in the factored ordering.
    fn substitute(&mut self, b: &mut [f64]) {
        let m = self.m;
        if self.in_place {
            // Rows already in the factored order (a chain's joints listed from the ground
            // out) are solved in place.
            self.substitute_in(&mut b[..m]);
            return;
        }
        let mut x = std::mem::take(&mut self.work);
        // Every position below m takes a row; the padding's is zero.
        x[m..].iter_mut().for_each(|v| *v = 0.0);
        for r in 0..m {
            x[self.pos[r]] = b[r];
        }
        self.substitute_in(&mut x);
        for r in 0..m {
            b[r] = x[self.pos[r]];
        }
        self.work = x;
    }

    /// [`Envelope::substitute`] on a right-hand side in the factored ordering, padded to
    /// whole blocks.
    fn substitute_in(&self, x: &mut [f64]) {
        if self.tridiagonal {
            self.substitute_tridiagonal(x);
            return;
        }
        let (lo, up) = self.vals.split_at(self.len);
        let get = |x: &[f64], k: usize| [x[2 * k], x[2 * k + 1]];
        // L z = x, by block rows.
        for i in 0..self.nb {
            let (fi, si) = (self.first[i], self.start[i]);
            let mut acc = get(x, i);
            for k in fi..i {
                let p = block_apply(&lo[si + k - fi], get(x, k));
                acc = [acc[0] - p[0], acc[1] - p[1]];
            }
            x[2 * i] = acc[0];
            x[2 * i + 1] = acc[1];
        }
        // U y = z, by block columns.
        for i in (0..self.nb).rev() {
            let (fi, si) = (self.first[i], self.start[i]);
            let y = block_apply(&self.dinv[i], get(x, i));
            x[2 * i] = y[0];
            x[2 * i + 1] = y[1];
            for k in fi..i {
                let p = block_apply(&up[si + k - fi], y);
                x[2 * k] -= p[0];
                x[2 * k + 1] -= p[1];
            }
        }
    }

    /// [`Envelope::substitute_in`] where every block row couples at most with the one
    /// before it (a chain, any serial mechanism): the twisted passes on x alone.
    fn substitute_tridiagonal(&self, x: &mut [f64]) {
        struct Alone;
        impl Rows for Alone {
            #[inline(always)]
            fn rhs(&self, i: usize, v: &[f64]) -> [f64; 2] {
                [v[2 * i], v[2 * i + 1]]
            }
            #[inline(always)]
            fn done(&mut self, _: usize, _: [f64; 2]) {}
        }
        self.twisted_passes(x, &mut Alone);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BodyId;

    /// Deterministic pseudo-random numbers in [−1, 1).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn rows_between(pairs: &[(usize, usize)], seed: &mut u64) -> Vec<Row> {
        pairs
            .iter()
            .map(|&(a, b)| Row {
                a: BodyId(a),
                b: BodyId(b),
                phi: 0.0,
                ja: [lcg(seed), lcg(seed), lcg(seed)],
                jb: if b == 0 { [0.0; 3] } else { [lcg(seed), lcg(seed), lcg(seed)] },
                phi_t: 0.0,
                gamma: 0.0,
            })
            .collect()
    }

    /// (bodies, the body pair of each row) of a 12-link chain, a closed loop with a driver
    /// listed last, rows listed out of body order, a hub body pinned to six others (whose
    /// rows all couple), a pendulum, and four rows whose two blocks share three bodies.
    fn patterns() -> Vec<(usize, Vec<(usize, usize)>)> {
        vec![
            (12, (1..=12).flat_map(|k| [(k, k - 1), (k, k - 1)]).collect()),
            (3, vec![(1, 0), (1, 0), (2, 1), (2, 1), (3, 2), (3, 2), (3, 0), (3, 0), (1, 0)]),
            (4, vec![(4, 3), (2, 0), (4, 0), (1, 2), (3, 1), (4, 2), (2, 0), (1, 0), (3, 4), (1, 0), (3, 2)]),
            (7, vec![(1, 0), (1, 0), (2, 1), (2, 1), (3, 1), (3, 1), (4, 1), (4, 1), (5, 1), (5, 1), (6, 1), (6, 1), (7, 1)]),
            (1, vec![(1, 0), (1, 0)]),
            (4, vec![(1, 2), (3, 4), (1, 3), (2, 4)]),
            // Serial mechanisms for the twisted factorization's ends and middle: two block
            // rows; an odd row count (padded); two chains side by side (a block row not
            // coupled with the one before); and an odd number of block rows.
            (2, vec![(1, 0), (1, 0), (2, 1), (2, 1)]),
            (3, vec![(1, 0), (1, 0), (2, 1), (2, 1), (3, 2)]),
            (4, vec![(1, 0), (1, 0), (2, 1), (2, 1), (3, 0), (3, 0), (4, 3), (4, 3)]),
            (5, (1..=5).flat_map(|k| [(k, k - 1), (k, k - 1)]).collect()),
            // Long enough for `solve_between`'s fused passes.
            (20, (1..=20).flat_map(|k| [(k, k - 1), (k, k - 1)]).collect()),
        ]
    }

    /// The patterns exercise every way a block of S is filled: from one shared body, from
    /// two, and from more (which adds), with odd row counts padded.
    #[test]
    fn patterns_cover_every_fill() {
        let mut seed = 5;
        let envs: Vec<Envelope> = patterns().into_iter().map(|(_, pairs)| Envelope::new(&rows_between(&pairs, &mut seed))).collect();
        assert!(envs.iter().any(|e| !e.shared1.is_empty() && !e.shared1_upper.is_empty()));
        assert!(envs.iter().any(|e| !e.shared2.is_empty()));
        assert!(envs.iter().any(|e| !e.shared_more.is_empty()));
        assert!(envs.iter().any(|e| e.m % 2 == 1));
        assert!(envs.iter().any(|e| !e.zeros.is_empty()));
        assert!(envs.iter().any(|e| e.tridiagonal) && envs.iter().any(|e| !e.tridiagonal));
        // Serial ones padded, with an uncoupled block row, and with 1, 2 and odd block rows.
        let serial: Vec<&Envelope> = envs.iter().filter(|e| e.tridiagonal).collect();
        assert!(serial.iter().any(|e| e.m % 2 == 1));
        assert!(serial.iter().any(|e| (1..e.nb).any(|i| e.first[i] == i)));
        for nb in [1, 2, 5, 12] {
            assert!(serial.iter().any(|e| e.nb == nb), "{nb} block rows");
        }
        assert!(serial.iter().any(|e| e.in_place && e.nb >= FUSED_BLOCKS));
    }

    /// The envelope solve against a dense solve of J W Jᵀ y = b, on the
    /// [`patterns`].
    #[test]
    fn envelope_solves_like_dense() {
        let mut seed = 7;
        for (nb, pairs) in patterns() {
            let rows = rows_between(&pairs, &mut seed);
            let w: Vec<[f64; 3]> = (0..nb).map(|_| [1.0 + lcg(&mut seed).abs(), 1.5, 0.5 + lcg(&mut seed).abs()]).collect();
            let j = dense(&rows, 3 * nb);
            let wd = DMatrix::from_diagonal(&DVector::from_iterator(3 * nb, w.iter().flatten().cloned()));
            let s = &j * wd * j.transpose();
            let b: Vec<f64> = (0..rows.len()).map(|_| lcg(&mut seed)).collect();
            let expect = s.clone().lu().solve(&DVector::from_column_slice(&b)).expect("regular");
            let mut env = Envelope::new(&rows);
            assert!(env.factor(&rows, &w));
            let mut y = b.clone();
            env.solve_mut(&mut y);
            let scale = expect.amax().max(1.0);
            for (a, e) in y.iter().zip(expect.iter()) {
                assert!((a - e).abs() <= 1e-9 * scale, "{a} vs {e}");
            }
            // A refill with other values reuses the envelope.
            let w2: Vec<[f64; 3]> = w.iter().map(|x| [x[0] * 2.0, x[1], x[2] * 3.0]).collect();
            assert!(env.factor(&rows, &w2));
        }
        // A rank-deficient S (a row repeated) is refused.
        let mut rows = rows_between(&[(1, 0), (2, 1)], &mut seed);
        rows.push(rows[1]);
        assert!(!Envelope::new(&rows).factor(&rows, &[[1.0; 3]; 2]));
    }

    /// The unsymmetric A W Bᵀ (B a perturbed A, as in a Newton matrix) solved by the
    /// envelope LU against a dense LU, on the same patterns.
    #[test]
    fn envelope_lu_solves_like_dense() {
        let mut seed = 11;
        for (nb, pairs) in patterns() {
            let a = rows_between(&pairs, &mut seed);
            let b: Vec<Row> = a
                .iter()
                .map(|r| {
                    let mut r = *r;
                    for k in 0..3 {
                        r.ja[k] += 0.2 * lcg(&mut seed);
                        if r.b.0 != 0 {
                            r.jb[k] += 0.2 * lcg(&mut seed);
                        }
                    }
                    r
                })
                .collect();
            let w: Vec<[f64; 3]> = (0..nb).map(|_| [1.0 + lcg(&mut seed).abs(), 1.5, 0.5 + lcg(&mut seed).abs()]).collect();
            let wd = DMatrix::from_diagonal(&DVector::from_iterator(3 * nb, w.iter().flatten().cloned()));
            let s = dense(&a, 3 * nb) * &wd * dense(&b, 3 * nb).transpose();
            let rhs: Vec<f64> = (0..a.len()).map(|_| lcg(&mut seed)).collect();
            let expect = s.clone().lu().solve(&DVector::from_column_slice(&rhs)).expect("regular");
            let mut env = Envelope::new(&a);
            assert!(env.factor_lu(&a, &b, &w));
            let mut y = rhs.clone();
            env.solve_lu_mut(&mut y);
            let scale = expect.amax().max(1.0);
            for (got, e) in y.iter().zip(expect.iter()) {
                assert!((got - e).abs() <= 1e-9 * scale, "{got} vs {e}");
            }
            // The products with the blocks it was filled from: A x and W Bᵀ μ.
            let x = DVector::from_iterator(3 * nb, (0..3 * nb).map(|_| lcg(&mut seed)));
            let mut ax = rhs.clone();
            env.add_left_dot(x.as_slice(), -1.0, &mut ax);
            let expect_ax = DVector::from_column_slice(&rhs) - dense(&a, 3 * nb) * &x;
            let mut wbt = x.as_slice().to_vec();
            env.add_right_weighted_t(&rhs, -0.5, &mut wbt);
            let expect_wbt = &x - &wd * dense(&b, 3 * nb).transpose() * DVector::from_column_slice(&rhs) * 0.5;
            for (got, e) in ax.iter().zip(expect_ax.iter()).chain(wbt.iter().zip(expect_wbt.iter())) {
                assert!((got - e).abs() <= 1e-12 * (1.0 + e.abs()), "{got} vs {e}");
            }
            // The fused update: b ← S⁻¹ (b + s A x), x ← x − s W Bᵀ b, for both signs (the
            // 20-link chain takes the fused passes; the others the separate steps).
            for sign in [-1.0, 1.0] {
                let (mut xs, mut bs) = (x.as_slice().to_vec(), rhs.clone());
                env.solve_between(&mut xs, sign, &mut bs);
                let mu = s.clone().lu().solve(&(DVector::from_column_slice(&rhs) + dense(&a, 3 * nb) * &x * sign)).expect("regular");
                let expect_x = &x - &wd * dense(&b, 3 * nb).transpose() * &mu * sign;
                let scale = mu.amax().max(1.0);
                for (got, e) in bs.iter().zip(mu.iter()).chain(xs.iter().zip(expect_x.iter())) {
                    assert!((got - e).abs() <= 1e-9 * scale, "s {sign}: {got} vs {e}");
                }
            }
            // The symmetric factorization still works on the same envelope afterwards.
            assert!(env.factor(&a, &w));
        }
        // A singular S (a row repeated) is refused.
        let mut rows = rows_between(&[(1, 0), (2, 1)], &mut seed);
        rows.push(rows[1]);
        assert!(!Envelope::new(&rows).factor_lu(&rows, &rows, &[[1.0; 3]; 2]));
    }
}
