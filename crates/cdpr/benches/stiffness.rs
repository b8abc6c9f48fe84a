//! Stiffness benchmarks (issue 17 item 4: stiffness per pose, 8 cables, sagging ≤ 5 µs), on
//! tho8 and large16 with coupled elastic-catenary cables, 64 poses on a circle:
//!
//! - `tangent_stiffness`: `K` (6 × 6) from the cables the IK solved at the pose (8 in-plane
//!   sensitivities, the out-of-plane turns, the assembly) — the stiffness proper;
//! - `with_modes`: `K` reduced to the pattern, the mass matrix, the natural frequencies and the
//!   smallest translational stiffness ([`analyse`]);
//! - `pipeline`: [`StiffnessSolver::stiffness`] + [`analyse`], the coupled sag IK included (what
//!   `cdpr stiffness` does per pose; the IK dominates).

use std::hint::black_box;

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CableSolution};
use cdpr::dynamics::RigidBody;
use cdpr::model::builtin;
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::sag::stiffness::{analyse, tangent_stiffness, PatternMatrix};
use cdpr::sag::Coupling;
use cdpr::statics::Load;
use cdpr::stiffness::{StiffnessSettings, StiffnessSolver};
use cdpr::Pose;
use criterion::{criterion_group, criterion_main, Criterion};

/// 64 poses on a circle with a small wobble (as in the sag benchmarks).
fn poses(radius: f64, z: f64) -> Vec<[f64; 6]> {
    (0..64)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 64.0;
            [
                radius * a.cos(),
                radius * a.sin(),
                z + 0.1 * (3.0 * a).sin(),
                0.02 * a.sin(),
                0.02 * a.cos(),
                0.03 * (2.0 * a).sin(),
            ]
        })
        .collect()
}

fn bench_stiffness(c: &mut Criterion) {
    let mut g = c.benchmark_group("stiffness_per_pose");
    for (name, radius, z) in [("tho8", 1.0, 1.0), ("large16", 2.5, 2.0)] {
        let robot = builtin(name).unwrap();
        let settings = StiffnessSettings::default();
        let ik_settings = PipelineSettings {
            cable: CableModel::ElasticCatenary,
            coupling: Coupling::Coupled,
            ..PipelineSettings::default()
        };
        assert_eq!(settings.pipeline, ik_settings);
        let mut ik = Pipeline::new(&robot, ik_settings);
        let solved: Vec<(Pose, Vec<CableSolution>)> = poses(radius, z)
            .iter()
            .map(|p| {
                let r = ik.solve(&robot, p);
                assert_eq!(r.status.name(), "ok");
                (Pose::from_slice(p).unwrap(), ik.cable_solutions().to_vec())
            })
            .collect();
        let solvers = cable_solvers(&robot, CableModel::ElasticCatenary);
        let body = RigidBody::for_robot(&robot, &Load::default());
        let mut k = 0;
        g.bench_function(format!("{name}/tangent_stiffness"), |b| {
            b.iter(|| {
                k = (k + 1) % solved.len();
                let (pose, cables) = &solved[k];
                black_box(
                    tangent_stiffness(&robot, black_box(pose), &solvers, cables, |_| None).unwrap(),
                )
            })
        });
        g.bench_function(format!("{name}/with_modes"), |b| {
            b.iter(|| {
                k = (k + 1) % solved.len();
                let (pose, cables) = &solved[k];
                let k6 =
                    tangent_stiffness(&robot, black_box(pose), &solvers, cables, |_| None).unwrap();
                let kr = PatternMatrix::reduce(robot.motion(), &k6);
                let mr = PatternMatrix::reduce(robot.motion(), &body.mass_matrix(&pose.rotation()));
                black_box(analyse(robot.motion(), &kr, &mr).unwrap())
            })
        });
        let mut solver = StiffnessSolver::new(&robot, settings);
        let raw = poses(radius, z);
        g.bench_function(format!("{name}/pipeline"), |b| {
            b.iter(|| {
                k = (k + 1) % raw.len();
                let ps = solver.stiffness(&robot, black_box(&raw[k])).unwrap();
                black_box(analyse(robot.motion(), &ps.stiffness, &ps.mass).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_stiffness);
criterion_main!(benches);
