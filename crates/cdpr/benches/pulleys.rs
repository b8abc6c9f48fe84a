//! Guide pulleys (issue 16): decoupled sag IK per pose with pulleys against the same robot
//! without them (target: at most 2× the time), on large16 (vertical swivel axes) and tho8
//! (axes tilted 45°: the general-axis solve), catenary and elastic catenary, `qpa`; and the
//! sagging FK over pulleys per pose (tho8 with pulleys, the coupled IK's lengths of 16 of
//! those poses), from the default start (`cold`) and from the pose as the guess.

use std::hint::black_box;

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::sag::{Coupling, SagFkSettings, SagFkSolver};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::Pose;
use cdpr::Robot;
use criterion::{criterion_group, criterion_main, Criterion};

const LARGE: &str = include_str!("../../../examples/robots/large16-pulleys.toml");
const SMALL: &str = include_str!("../../../examples/robots/tho8-pulleys.toml");

/// 64 poses on a circle with a small wobble (as in the `sag` bench).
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

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("pulley_sag_ik_per_pose");
    let cases = [("large16", LARGE, 2.5, 2.0), ("tho8", SMALL, 1.0, 1.0)];
    for (name, text, radius, z) in cases {
        let plain = builtin(name).unwrap();
        let pulleys = Robot::from_toml(text, name).unwrap();
        let ps = poses(radius, z);
        for cable in [CableModel::Catenary, CableModel::ElasticCatenary] {
            for (label, robot) in [("plain", &plain), ("pulleys", &pulleys)] {
                let settings = PipelineSettings {
                    tension: TensionSettings {
                        method: TensionMethod::Qpa,
                        reference: TensionReference::Min,
                    },
                    cable,
                    coupling: Coupling::Decoupled,
                    ..PipelineSettings::default()
                };
                let mut solver = Pipeline::new(robot, settings);
                let mut report = solver.solve(robot, &ps[0]);
                assert_eq!(report.status, cdpr::pipeline::IkStatus::Ok);
                let mut k = 0;
                g.bench_function(format!("{name}/{}/{label}", cable.name()), |b| {
                    b.iter(|| {
                        k = (k + 1) % ps.len();
                        solver.solve_into(robot, black_box(&ps[k]), &mut report);
                        black_box(&report);
                    })
                });
            }
        }
    }
    g.finish();
}

fn bench_fk(c: &mut Criterion) {
    let mut g = c.benchmark_group("pulley_sagging_fk_per_pose");
    g.sample_size(10);
    let robot = Robot::from_toml(SMALL, "tho8").unwrap();
    let ps: Vec<[f64; 6]> = poses(1.0, 1.0).into_iter().step_by(4).collect();
    let (fk, load) = (SagFkSettings::default(), Load::default());
    for cable in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let settings = PipelineSettings {
            tension: TensionSettings {
                method: TensionMethod::Qpa,
                reference: TensionReference::Min,
            },
            cable,
            coupling: Coupling::Coupled,
            ..PipelineSettings::default()
        };
        let mut ik = Pipeline::new(&robot, settings);
        let lengths: Vec<Vec<f64>> = (ps.iter())
            .map(|p| {
                ik.solve(&robot, p)
                    .cables
                    .iter()
                    .map(|c| c.length_m)
                    .collect()
            })
            .collect();
        let mut solver = SagFkSolver::new(&robot, cable);
        for (label, guess) in [("cold", false), ("guess", true)] {
            let mut k = 0;
            g.bench_function(format!("tho8/{}/{label}", cable.name()), |b| {
                b.iter(|| {
                    k = (k + 1) % ps.len();
                    let pose = Pose::from_slice(&ps[k]).unwrap();
                    let at = guess.then_some(&pose);
                    black_box(solver.solve(&robot, &lengths[k], &load, at, &fk).unwrap())
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench, bench_fk);
criterion_main!(benches);
