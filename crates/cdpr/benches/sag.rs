//! Robot-level sag benchmarks (issue 3 item 7, SPEC §6): decoupled sag IK per pose (8 cables,
//! tho8 and large16), coupled sag IK per pose, sagging forward kinematics per pose.

use std::hint::black_box;

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::sag::{sagging_fk, CoupledSettings, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use criterion::{criterion_group, criterion_main, Criterion};

/// 64 poses on a circle with a small wobble: the reference trajectory of the thesis' figures.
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
        ] {
            let mut s = settings(method, cable, coupling);
            s.warm_start = label.ends_with("_warm");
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

fn bench_fk(c: &mut Criterion) {
    let mut g = c.benchmark_group("sagging_fk_per_pose");
    g.sample_size(20);
    let robot = builtin("tho8").unwrap();
    let ps = poses(1.0, 1.0);
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let mut solver = Pipeline::new(
            &robot,
            settings(TensionMethod::Qpa, model, Coupling::Coupled),
        );
        let lengths: Vec<Vec<f64>> = ps
            .iter()
            .map(|p| {
                solver
                    .solve(&robot, p)
                    .cables
                    .iter()
                    .map(|c| c.length_m)
                    .collect()
            })
            .collect();
        let mut k = 0;
        g.bench_function(format!("tho8/{}", model.name()), |b| {
            b.iter(|| {
                k = (k + 1) % lengths.len();
                black_box(
                    sagging_fk(
                        &robot,
                        model,
                        &lengths[k],
                        &Load::default(),
                        None,
                        &SagFkSettings::default(),
                    )
                    .unwrap(),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_ik, bench_fk);
criterion_main!(benches);
