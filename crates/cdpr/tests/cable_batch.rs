//! `TensionBatch::solve_cold` (the IK's lockstep per-cable solve) gives bit for bit what
//! `CableSolver::solve_tension` gives cable by cable, on every path: the Newton fast path,
//! its fallbacks (large sag, vertical, infeasible, invalid input) and every cable model.

use cdpr::cable::{CableModel, CableParams, CableSolution, CableSolver, TensionBatch};

/// xorshift64*: a fixed, dependency-free sequence in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn bits(s: &CableSolution) -> String {
    // Debug prints every float exactly (shortest round trip), NaN and -0.0 included.
    format!("{s:?}")
}

#[test]
fn batch_equals_cable_by_cable() {
    let models = [
        CableModel::Straight,
        CableModel::Elastic,
        CableModel::Catenary,
        CableModel::ElasticCatenary,
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut batch = TensionBatch::default();
    let (mut fast_like, mut total) = (0, 0);
    for round in 0..3000 {
        let m = 1 + round % 16;
        let mut solvers = Vec::new();
        let mut ends = Vec::new();
        for _ in 0..m {
            let model = models[(rng.next() * 4.0) as usize % 4];
            let d = 0.002 + 0.008 * rng.next();
            solvers.push(CableSolver::new(model, CableParams::steel(d, 9.81)));
            let chord = 0.5 + 25.0 * rng.next();
            let angle = std::f64::consts::PI * (rng.next() - 0.5);
            let (mut x, z) = (chord * angle.cos(), chord * angle.sin());
            let mut tau = 1.0 + 1000.0 * rng.next();
            match (rng.next() * 12.0) as usize {
                0 => x = 0.0,                // vertical
                1 => tau = 0.5 + rng.next(), // large sag or infeasible
                2 => tau = f64::NAN,         // invalid
                3 => x = -x,                 // invalid end point
                4 => tau = 5.0 * rng.next(), // heavy sag
                _ => {}
            }
            fast_like += usize::from(tau.is_finite() && x > 0.0 && tau > 50.0);
            ends.push((x, z, tau));
        }
        total += m;
        let mut out = vec![solvers[0].solve_tension(1.0, 0.0, 1.0); m];
        batch.solve_cold(&solvers, &ends, &mut out);
        for (i, ((s, &(x, z, tau)), got)) in solvers.iter().zip(&ends).zip(&out).enumerate() {
            let want = s.solve_tension(x, z, tau);
            assert_eq!(bits(got), bits(&want), "round {round} cable {i}: {ends:?}");
        }
    }
    assert!(
        fast_like > total / 2,
        "{fast_like} of {total} on the fast path"
    );
}
