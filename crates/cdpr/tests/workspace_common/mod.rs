//! Helpers shared by the workspace tests: robot files built in code, a deterministic random
//! generator, and an independent LP reference (microlp).

#![allow(dead_code)]

use cdpr::Robot;
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::DMatrix;

/// A robot from anchors and attachments (platform 10 kg, COM at the origin).
pub fn robot(motion: &str, cables: &[([f64; 3], [f64; 3])], tmin: f64, tmax: f64) -> Robot {
    robot_with_mass(motion, cables, tmin, tmax, 10.0, [0.0; 3])
}

/// A robot with a given mass and COM.
pub fn robot_with_mass(
    motion: &str,
    cables: &[([f64; 3], [f64; 3])],
    tmin: f64,
    tmax: f64,
    mass: f64,
    com: [f64; 3],
) -> Robot {
    let mut s = format!(
        "name = \"test\"\nmotion = \"{motion}\"\n[platform]\nmass_kg = {mass:?}\ncom_m = {com:?}\n\
         inertia_kg_m2 = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n[cable]\ndiameter_m = 0.002\n\
         material = \"steel\"\ntension_min_n = {tmin:?}\ntension_max_n = {tmax:?}\n"
    );
    for (a, b) in cables {
        s.push_str(&format!(
            "[[cables]]\nanchor_m = {a:?}\nattachment_m = {b:?}\n"
        ));
    }
    Robot::from_toml(&s, "test.toml").expect("test robot is valid")
}

/// xorshift64*: deterministic, no dependency.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// A random robot of a motion pattern with `m` cables: anchors on a box around the origin,
/// attachments on a small platform; planar patterns live in the x–z plane, point patterns
/// have all attachments at the origin.
pub fn random_robot(rng: &mut Rng, motion: &str, m: usize) -> Robot {
    let planar = matches!(motion, "2T" | "1R2T");
    let point = matches!(motion, "2T" | "3T");
    let cables: Vec<([f64; 3], [f64; 3])> = (0..m)
        .map(|_| {
            let mut a = [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-1.0, 3.0),
            ];
            let mut b = [
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
            ];
            if planar {
                a[1] = 0.0;
                b[1] = 0.0;
            }
            if point {
                b = [0.0; 3];
            }
            (a, b)
        })
        .collect();
    let tmin = rng.range(0.0, 20.0);
    let tmax = tmin + rng.range(100.0, 800.0);
    robot_with_mass(motion, &cables, tmin, tmax, rng.range(1.0, 30.0), [0.0; 3])
}

/// Reference LP: `max t` s.t. `A τ = b`, `lo + α t ≤ τ ≤ hi − β t`, with `t ≤ t_cap`.
/// Returns `None` when infeasible (for every t).
pub fn lp_max_shift(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    alpha: f64,
    beta: f64,
    t_cap: f64,
) -> Option<f64> {
    let (n, m) = (a.nrows(), a.ncols());
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let t = p.add_var(1.0, (-1e6, t_cap));
    let tau: Vec<_> = (0..m)
        .map(|_| p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    for r in 0..n {
        let row: Vec<_> = (0..m).map(|k| (tau[k], a[(r, k)])).collect();
        p.add_constraint(row.as_slice(), ComparisonOp::Eq, b[r]);
    }
    for k in 0..m {
        p.add_constraint([(tau[k], 1.0), (t, -alpha)], ComparisonOp::Ge, lo[k]);
        p.add_constraint([(tau[k], 1.0), (t, beta)], ComparisonOp::Le, hi[k]);
    }
    match p.solve() {
        Ok(outcome) => Some(outcome.into_solution().expect("no time limit").objective()),
        Err(microlp::Error::Infeasible) => None,
        Err(e) => panic!("reference LP failed: {e:?}"),
    }
}

/// Reference feasibility: some `τ ∈ [lo, hi]` with `A τ = b`.
pub fn lp_feasible(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64]) -> bool {
    let (n, m) = (a.nrows(), a.ncols());
    let mut p = Problem::new(OptimizationDirection::Minimize);
    let tau: Vec<_> = (0..m).map(|k| p.add_var(0.0, (lo[k], hi[k]))).collect();
    for r in 0..n {
        let row: Vec<_> = (0..m).map(|k| (tau[k], a[(r, k)])).collect();
        p.add_constraint(row.as_slice(), ComparisonOp::Eq, b[r]);
    }
    match p.solve() {
        Ok(_) => true,
        Err(microlp::Error::Infeasible) => false,
        Err(e) => panic!("reference LP failed: {e:?}"),
    }
}

/// The tho8 geometry scaled to a 4 × 4 × 3.2 m frame, every coordinate perturbed by up to
/// ±0.15 m: a spatial robot with a sizeable wrench-feasible workspace.
pub fn perturbed_tho8(rng: &mut Rng, motion: &str) -> Robot {
    let tho8 = cdpr::model::builtin("tho8").unwrap();
    let cables: Vec<([f64; 3], [f64; 3])> = tho8
        .cables()
        .iter()
        .map(|c| {
            let a = c.anchor_m * 0.8;
            let b = c.attachment_m;
            (
                [a.x, a.y, a.z].map(|v| v + rng.range(-0.15, 0.15)),
                [b.x, b.y, b.z].map(|v| v + rng.range(-0.05, 0.05)),
            )
        })
        .collect();
    robot_with_mass(
        motion,
        &cables,
        10.0,
        1000.0,
        rng.range(10.0, 80.0),
        [0.0; 3],
    )
}
