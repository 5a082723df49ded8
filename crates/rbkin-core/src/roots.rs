//! Brent's method (van Wijngaarden–Dekker–Brent) as a step machine: the one root finder of
//! the cycle analysis (roots of rates in time) and the studies (a scene number for a target).
//!
//! The caller owns the evaluations: [`Brent::next`] proposes the next point (or says the
//! bracket has closed to the tolerance the caller gives), [`Brent::accept`] takes its value,
//! and [`Brent::retreat`] halves a step whose evaluation failed, toward the best point. Each
//! step is inverse quadratic interpolation, a secant or a bisection, with Brent's safeguards,
//! so the bracket [b, c] always holds a sign change.

/// The state of one Brent iteration on a bracket with g(a)·g(b) < 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Brent {
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    c: f64,
    fc: f64,
    d: f64,
    e: f64,
    /// The last step proposed (from b).
    step: f64,
}

impl Brent {
    /// Starts on the bracket [a, b] with values fa, fb of opposite signs.
    pub fn new((a, fa): (f64, f64), (b, fb): (f64, f64)) -> Self {
        Brent { a, fa, b, fb, c: b, fc: fb, d: b - a, e: b - a, step: 0.0 }
    }

    /// The best point so far and its value.
    pub fn best(&self) -> (f64, f64) {
        (self.b, self.fb)
    }

    /// The bracket around the root, lower end first.
    pub fn bracket(&self) -> [f64; 2] {
        [self.b.min(self.c), self.b.max(self.c)]
    }

    /// The next point to evaluate, or `None` when the bracket is within `tol(b)` of the best
    /// point b (or g(b) = 0): then [`Brent::best`] is the root.
    pub fn next(&mut self, tol: impl Fn(f64) -> f64) -> Option<f64> {
        if (self.fb > 0.0) == (self.fc > 0.0) {
            // c must lie across the root from b.
            self.c = self.a;
            self.fc = self.fa;
            self.d = self.b - self.a;
            self.e = self.d;
        }
        if self.fc.abs() < self.fb.abs() {
            // b is the best point so far.
            self.a = self.b;
            self.b = self.c;
            self.c = self.a;
            self.fa = self.fb;
            self.fb = self.fc;
            self.fc = self.fa;
        }
        let tol1 = 2.0 * f64::EPSILON * self.b.abs() + 0.5 * tol(self.b);
        let xm = 0.5 * (self.c - self.b);
        if xm.abs() <= tol1 || self.fb == 0.0 {
            return None;
        }
        if self.e.abs() >= tol1 && self.fa.abs() > self.fb.abs() {
            let s = self.fb / self.fa;
            let (mut p, mut q) = if self.a == self.c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let (qa, r) = (self.fa / self.fc, self.fb / self.fc);
                (s * (2.0 * xm * qa * (qa - r) - (self.b - self.a) * (r - 1.0)), (qa - 1.0) * (r - 1.0) * (s - 1.0))
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((self.e * q).abs()) {
                self.e = self.d;
                self.d = p / q;
            } else {
                self.d = xm;
                self.e = self.d;
            }
        } else {
            self.d = xm;
            self.e = self.d;
        }
        self.step = if self.d.abs() > tol1 { self.d } else { tol1.copysign(xm) };
        Some(self.b + self.step)
    }

    /// The value at the point [`Brent::next`] proposed.
    pub fn accept(&mut self, fx: f64) {
        self.a = self.b;
        self.fa = self.fb;
        self.b += self.step;
        self.fb = fx;
    }

    /// The proposed point could not be evaluated: the step is halved toward the best point,
    /// and the new point returned (`None` once the step is below `min_step`).
    pub fn retreat(&mut self, min_step: f64) -> Option<f64> {
        if self.step.abs() <= min_step {
            return None;
        }
        self.step *= 0.5;
        self.d = self.step;
        self.e = self.step;
        Some(self.b + self.step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs Brent on g to an absolute tolerance, counting evaluations.
    fn solve(g: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, usize) {
        let mut br = Brent::new((a, g(a)), (b, g(b)));
        let mut n = 0;
        while let Some(x) = br.next(|_| tol) {
            br.accept(g(x));
            n += 1;
            assert!(n < 100, "no convergence");
        }
        (br.best().0, n)
    }

    #[test]
    fn brent_finds_the_classic_roots_in_few_steps() {
        // x³ − 2x − 5 = 0 (Wallis's equation): 2.0945514815423265.
        let (x, n) = solve(|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0, 1e-14);
        assert!((x - 2.094_551_481_542_326_5).abs() < 1e-13 && n <= 12, "{x} in {n}");
        // cos x = x: 0.7390851332151607.
        let (x, n) = solve(|x| x.cos() - x, 0.0, 1.0, 1e-14);
        assert!((x - 0.739_085_133_215_160_7).abs() < 1e-13 && n <= 12, "{x} in {n}");
        // A step function still brackets: bisection takes over.
        let (x, _) = solve(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, 1.0, 1e-12);
        assert!((x - 0.3).abs() < 1e-11, "{x}");
    }

    #[test]
    fn a_failed_evaluation_is_retried_closer_to_the_best_point() {
        let mut br = Brent::new((0.0, -1.0), (4.0, 3.0));
        let x = br.next(|_| 1e-12).expect("a step");
        let y = br.retreat(1e-12).expect("a shorter step");
        let (b, _) = br.best();
        assert!((y - b).abs() < (x - b).abs() && (y - b).abs() > 0.0, "{x} {y} {b}");
        let mut small = Brent::new((0.0, -1.0), (1e-13, 1.0));
        small.next(|_| 1e-20);
        let mut left = 10;
        while small.retreat(1e-12).is_some() {
            left -= 1;
            assert!(left > 0, "the retreat ends");
        }
    }
}
