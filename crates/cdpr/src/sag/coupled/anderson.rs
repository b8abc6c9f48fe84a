//! Anderson acceleration (type II, depth `p`) of a fixed-point iteration `x ← T(x)`, used by
//! the coupled sag IK over guide pulleys ([`super::over_pulleys`]), whose plain iteration
//! converges linearly (as slowly as 0.8× per step on some poses of large robots).
//!
//! With residuals `f_k = T(x_k) − x_k`, the next iterate is
//! `x_{k+1} = T(x_k) − Σ_j γ_j (T(x_{k−j+1}) − T(x_{k−j}))`, where `γ` minimises
//! `‖f_k − Σ_j γ_j (f_{k−j+1} − f_{k−j})‖₂` (a small least-squares problem solved by the
//! normal equations with Tikhonov regularisation).

use nalgebra::{DMatrix, DVector};

/// Anderson mixing state for vectors of length `m`.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    prev_x: Option<DVector<f64>>,
    prev_g: Option<DVector<f64>>,
    /// Columns: differences of residuals.
    df: Vec<DVector<f64>>,
    /// Columns: differences of map values.
    dg: Vec<DVector<f64>>,
}

impl Anderson {
    /// A mixer keeping the last `depth` differences (0: plain iteration).
    pub fn new(depth: usize) -> Anderson {
        Anderson {
            depth,
            prev_x: None,
            prev_g: None,
            df: Vec::new(),
            dg: Vec::new(),
        }
    }

    /// Forgets the history (e.g. after the active set changed).
    pub fn reset(&mut self) {
        self.prev_x = None;
        self.prev_g = None;
        self.df.clear();
        self.dg.clear();
    }

    /// Given the current iterate `x` and `g = T(x)`, returns the next iterate.
    pub fn step(&mut self, x: &DVector<f64>, g: &DVector<f64>) -> DVector<f64> {
        let f = g - x;
        if let (Some(px), Some(pg)) = (&self.prev_x, &self.prev_g) {
            let pf = pg - px;
            self.df.push(&f - pf);
            self.dg.push(g - pg);
            if self.df.len() > self.depth {
                self.df.remove(0);
                self.dg.remove(0);
            }
        }
        self.prev_x = Some(x.clone());
        self.prev_g = Some(g.clone());
        let k = self.df.len();
        if k == 0 || self.depth == 0 {
            return g.clone();
        }
        let m = x.len();
        let df = DMatrix::from_fn(m, k, |r, c| self.df[c][r]);
        let mut normal = df.transpose() * &df;
        let scale = (0..k)
            .map(|i| normal[(i, i)])
            .fold(0.0, f64::max)
            .max(1e-300);
        for i in 0..k {
            normal[(i, i)] += 1e-12 * scale;
        }
        let rhs = df.transpose() * &f;
        match normal.cholesky() {
            Some(ch) => {
                let gamma = ch.solve(&rhs);
                let mut next = g.clone();
                for (j, dgj) in self.dg.iter().enumerate() {
                    next -= dgj * gamma[j];
                }
                next
            }
            None => {
                self.reset();
                g.clone()
            }
        }
    }
}
