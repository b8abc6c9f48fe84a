//! The warm start of the sagging forward problem along a trajectory: the last two converged
//! solutions (lengths, pose, cable forces) and the start they predict for the next lengths.
//!
//! When the caller's guess is the last solution's pose (the plant passes the pose it found a
//! step ago), the start is the line through the last two solutions, placed along the
//! trajectory by their lengths ([`crate::sag::extrapolate::weights`], as the coupled IK's
//! warm start is by the cables' end points): a first-order prediction along a smooth
//! trajectory (one Newton step fewer). Where the lengths turn back or jump, or the guess is
//! another pose, the start is the guess with the last solution's forces.

use crate::sag::extrapolate;

/// One converged solution.
#[derive(Debug, Clone, Default)]
struct Entry {
    lengths: Vec<f64>,
    pose: [f64; 6],
    forces: Vec<(f64, f64)>,
}

/// The last two converged solutions, oldest first (buffers reused).
#[derive(Debug, Clone, Default)]
pub(super) struct History {
    entries: [Entry; 2],
    count: usize,
}

impl History {
    /// Forgets every solution (a solve that did not converge).
    pub fn clear(&mut self) {
        self.count = 0;
    }

    /// Records a converged solution.
    pub fn record(
        &mut self,
        lengths: &[f64],
        pose: [f64; 6],
        forces: impl Iterator<Item = (f64, f64)>,
    ) {
        self.entries.swap(0, 1);
        let e = &mut self.entries[1];
        e.lengths.clear();
        e.lengths.extend_from_slice(lengths);
        e.pose = pose;
        e.forces.clear();
        e.forces.extend(forces);
        self.count = (self.count + 1).min(2);
    }

    /// The start for `lengths` from `guess`: the pose into `q`, the forces into `hv`; `false`
    /// if there is no solution to start from.
    pub fn start(
        &self,
        lengths: &[f64],
        guess: &[f64; 6],
        q: &mut [f64; 6],
        hv: &mut Vec<(f64, f64)>,
    ) -> bool {
        if self.count == 0 {
            return false;
        }
        let last = &self.entries[1];
        *q = *guess;
        hv.clear();
        hv.extend_from_slice(&last.forces);
        let prev = &self.entries[0];
        let same = guess.iter().zip(&last.pose).all(|(a, b)| a == b);
        if self.count < 2 || !same || prev.lengths.len() != lengths.len() {
            return true;
        }
        // Coordinates: the new lengths (j = 0), the last solution's, the one before's.
        let coordinates = lengths.iter().zip(&last.lengths).zip(&prev.lengths);
        let (t, d1) = extrapolate::along(coordinates.map(|((&x, &p), &q)| ([x], [p], [q])));
        let w = extrapolate::weights(t, &[d1]);
        for (x, (x1, x0)) in q.iter_mut().zip(last.pose.iter().zip(&prev.pose)) {
            *x = w[0] * x1 + w[1] * x0;
        }
        for (f, (f1, f0)) in hv.iter_mut().zip(last.forces.iter().zip(&prev.forces)) {
            *f = (w[0] * f1.0 + w[1] * f0.0, w[0] * f1.1 + w[1] * f0.1);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::History;

    fn at(t: f64) -> (Vec<f64>, [f64; 6], Vec<(f64, f64)>) {
        let lengths = vec![2.0 + t, 3.0 - 0.5 * t];
        let pose = [t, 2.0 * t, 1.0, 0.0, 0.1 * t, 0.0];
        (
            lengths,
            pose,
            vec![(100.0 + 10.0 * t, 50.0 - t), (80.0, 40.0 + 3.0 * t)],
        )
    }

    #[test]
    fn the_secant_start_is_exact_on_data_linear_in_the_lengths() {
        let mut h = History::default();
        let (mut q, mut hv) = ([0.0; 6], Vec::new());
        assert!(!h.start(&at(0.0).0, &[0.0; 6], &mut q, &mut hv));
        for t in [0.0, 0.01] {
            let (l, p, f) = at(t);
            h.record(&l, p, f.into_iter());
        }
        // Further along the same line of lengths (s = 0.5 and s = 1.9).
        for t in [0.015, 0.029] {
            let (l, p, f) = at(t);
            assert!(h.start(&l, &at(0.01).1, &mut q, &mut hv));
            assert!(
                q.iter().zip(&p).all(|(a, b)| (a - b).abs() < 1e-12),
                "{q:?} {p:?}"
            );
            for (a, b) in hv.iter().zip(&f) {
                assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn another_guess_or_turning_lengths_start_from_the_guess_and_the_last_forces() {
        let mut h = History::default();
        for t in [0.0, 0.01] {
            let (l, p, f) = at(t);
            h.record(&l, p, f.into_iter());
        }
        let (mut q, mut hv) = ([0.0; 6], Vec::new());
        let last = at(0.01);
        // The caller's own prediction is used as it is.
        let guess = [0.5; 6];
        assert!(h.start(&at(0.02).0, &guess, &mut q, &mut hv));
        assert_eq!((q, &hv), (guess, &last.2));
        // Lengths moving back (s < 0) or past twice the last change: no extrapolation.
        for t in [0.0, 0.05] {
            assert!(h.start(&at(t).0, &last.1, &mut q, &mut hv));
            assert_eq!((q, &hv), (last.1, &last.2));
        }
        h.clear();
        assert!(!h.start(&at(0.02).0, &last.1, &mut q, &mut hv));
    }
}
