//! Robot-level sag benchmarks (issue 3 item 7, #19, #15.2, SPEC §6): decoupled sag IK per
//! pose (tho8 and large16), coupled sag IK per pose (cold: 64 poses around a circle, each
//! solved afresh; `_warm`: a 1000-pose trajectory, each pose started from the previous one),
//! sagging forward kinematics per pose (cold from the default start; `_warm`: the plant
//! along the 1000-pose trajectory, started from the previous pose) and the straight forward
//! kinematics from the default start.

use std::hint::black_box;

use cdpr::cable::CableModel;
use cdpr::kinematics::{forward_kinematics, FkSettings};
use cdpr::model::builtin;
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling, SagFkSettings, SagFkSolver};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use criterion::{criterion_group, criterion_main, Criterion};

/// 64 poses on a circle with a small wobble: the reference trajectory of the thesis' figures.
fn poses(radius: f64, z: f64) -> Vec<[f64; 6]> {
    trajectory(radius, z, 64)
}

/// `n` poses on the circle of [`poses`] (closed: the last is next to the first).
fn trajectory(radius: f64, z: f64, n: usize) -> Vec<[f64; 6]> {
    (0..n)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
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

fn settings(method: TensionMethod, cable: CableModel, coupling: Coupling) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method,
            reference: TensionReference::Min,
        },
        cable,
        coupling,
        coupled: CoupledSettings::default(),
        warm_start: false,
        load: Load::default(),
        surrogate: None,
    }
}

fn bench_ik(c: &mut Criterion) {
    let mut g = c.benchmark_group("sag_ik_per_pose");
    for (robot_name, radius, z) in [("tho8", 1.0, 1.0), ("large16", 2.5, 2.0)] {
        let robot = builtin(robot_name).unwrap();
        let ps = poses(radius, z);
        for (label, method, cable, coupling) in [
            (
                "straight_dsa",
                TensionMethod::Dsa,
                CableModel::Straight,
                Coupling::Decoupled,
            ),
            (
                "decoupled_catenary_dsa",
                TensionMethod::Dsa,
                CableModel::Catenary,
                Coupling::Decoupled,
            ),
            (
                "decoupled_catenary_qpa",
                TensionMethod::Qpa,
                CableModel::Catenary,
                Coupling::Decoupled,
            ),
            (
                "decoupled_elastic_catenary_qpa",
                TensionMethod::Qpa,
                CableModel::ElasticCatenary,
                Coupling::Decoupled,
            ),
            (
                "coupled_catenary_qpa",
                TensionMethod::Qpa,
                CableModel::Catenary,
                Coupling::Coupled,
            ),
            (
                "coupled_catenary_dsa",
                TensionMethod::Dsa,
                CableModel::Catenary,
                Coupling::Coupled,
            ),
            (
                "coupled_elastic_catenary_qpa",
                TensionMethod::Qpa,
                CableModel::ElasticCatenary,
                Coupling::Coupled,
            ),
            (
                "coupled_catenary_qpa_warm",
                TensionMethod::Qpa,
                CableModel::Catenary,
                Coupling::Coupled,
            ),
            (
                "coupled_catenary_dsa_warm",
                TensionMethod::Dsa,
                CableModel::Catenary,
                Coupling::Coupled,
            ),
        ] {
            let mut s = settings(method, cable, coupling);
            s.warm_start = label.ends_with("_warm");
            let ps = if s.warm_start {
                trajectory(radius, z, 1000)
            } else {
                ps.clone()
            };
            let mut solver = Pipeline::new(&robot, s);
            let mut report = solver.solve(&robot, &ps[0]);
            let mut k = 0;
            g.bench_function(format!("{robot_name}/{label}"), |b| {
                b.iter(|| {
                    k = (k + 1) % ps.len();
                    solver.solve_into(&robot, black_box(&ps[k]), &mut report);
                    black_box(&report);
                })
            });
        }
    }
    g.finish();
}

/// Unstrained lengths of the coupled (exact) IK at `poses`.
fn coupled_lengths(robot: &cdpr::Robot, model: CableModel, poses: &[[f64; 6]]) -> Vec<Vec<f64>> {
    let mut solver = Pipeline::new(
        robot,
        settings(TensionMethod::Qpa, model, Coupling::Coupled),
    );
    poses
        .iter()
        .map(|p| {
            (solver.solve(robot, p).cables.iter())
                .map(|c| c.length_m)
                .collect()
        })
        .collect()
}

fn bench_fk(c: &mut Criterion) {
    let mut g = c.benchmark_group("sagging_fk_per_pose");
    g.sample_size(20);
    let robot = builtin("tho8").unwrap();
    let ps = poses(1.0, 1.0);
    let path = trajectory(1.0, 1.0, 1000);
    let fk = SagFkSettings::default();
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let lengths = coupled_lengths(&robot, model, &ps);
        let mut solver = SagFkSolver::new(&robot, model);
        let mut k = 0;
        g.bench_function(format!("tho8/{}", model.name()), |b| {
            b.iter(|| {
                k = (k + 1) % lengths.len();
                let load = Load::default();
                black_box(solver.solve(&robot, &lengths[k], &load, None, &fk).unwrap())
            })
        });
        let lengths = coupled_lengths(&robot, model, &path);
        let mut solver = SagFkSolver::new(&robot, model).with_warm_start(true);
        let load = Load::default();
        let mut pose = solver
            .solve(&robot, &lengths[0], &load, None, &fk)
            .unwrap()
            .pose;
        let mut k = 0;
        g.bench_function(format!("tho8/{}_warm", model.name()), |b| {
            b.iter(|| {
                k = (k + 1) % lengths.len();
                let s = solver.solve(&robot, &lengths[k], &load, Some(&pose), &fk);
                pose = s.unwrap().pose;
                black_box(pose)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("straight_fk_per_pose");
    for (robot_name, radius, z) in [("tho8", 1.0, 1.0), ("large16", 2.5, 2.0)] {
        let robot = builtin(robot_name).unwrap();
        let lengths = coupled_lengths(&robot, CableModel::Straight, &poses(radius, z));
        let mut k = 0;
        g.bench_function(format!("{robot_name}/default_start"), |b| {
            b.iter(|| {
                k = (k + 1) % lengths.len();
                let fk = FkSettings::default();
                black_box(forward_kinematics(&robot, &lengths[k], None, &fk).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_ik, bench_fk);
criterion_main!(benches);
