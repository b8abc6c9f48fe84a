//! Per-kernel timings on a poses CSV, for `bench/compare.sh` (the Rust side of the SciPy
//! side-by-side table; `bench/reference/pipeline.py kernels` is the other side).
//!
//! ```text
//! cargo run --release -p cdpr --example kernels -- POSES.csv [ROBOT] [PASSES] [ICSPA.json]
//! ```
//!
//! The CSV has the header `x,y,z,rx,ry,rz` (as written by `bench/reference/make_poses.py`).
//! Each kernel runs over all poses `PASSES` times (default 15), timed in blocks of 64 poses
//! (cables for `trda_cable`, `icspa_cable`); the JSON printed on stdout holds, per kernel,
//! the median (and minimum) over the blocks of the time per pose (per cable for
//! `trda_cable` and `icspa_cable`), in µs, on one thread. Short blocks keep a preempted
//! block an outlier on a shared machine. Every solve is a cold start (no warm start from
//! the previous pose), like SciPy's.
//!
//! `icspa_cable` times the ICSPA sag prediction of the model file given as the fourth
//! argument (`models/icspa.json` or `models/icspa-scaled.json`, loaded with
//! [`SagPredictor::load`]): per cable of every DSA-feasible pose, the call the IK pipeline
//! makes for `--cable icspa:FILE` ([`IcspaModel::predict_weight`] with the straight chord,
//! the cable-plane `x_m`, `z_m`, the DSA tension and the cable's weight per metre; the
//! domain flag included). Without a model file it is `"n/a"`; a file that is not an ICSPA
//! model is an error.

use std::hint::black_box;
use std::time::Instant;

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CablePlane};
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::surrogate::{IcspaModel, SagPredictor};
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus,
};
use cdpr::{Pose, StraightIk};

fn read_poses(path: &str) -> Vec<[f64; 6]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::trim)
        .collect();
    let idx: Vec<usize> = ["x", "y", "z", "rx", "ry", "rz"]
        .iter()
        .map(|c| header.iter().position(|h| h == c).expect("pose column"))
        .collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').map(str::trim).collect();
            let mut p = [0.0; 6];
            for (d, &i) in p.iter_mut().zip(&idx) {
                *d = f[i].parse().expect("number");
            }
            p
        })
        .collect()
}

/// Units per timed block: short enough (tens of µs) that a block is rarely preempted on a
/// shared machine, long enough for the clock.
const BLOCK: usize = 64;

/// Median and minimum over the timed blocks of `passes` passes of the time per unit, in µs.
/// `run(a, b)` processes units `a..b`; each pass is cut into blocks of [`BLOCK`] units, each
/// timed on its own, so a block that was preempted is an outlier the median ignores.
fn time(passes: usize, units: usize, mut run: impl FnMut(usize, usize)) -> (f64, f64) {
    run(0, units); // warm-up
    let mut t = Vec::new();
    for _ in 0..passes {
        for a in (0..units).step_by(BLOCK) {
            let b = (a + BLOCK).min(units);
            let s = Instant::now();
            run(a, b);
            t.push(s.elapsed().as_secs_f64() * 1e6 / (b - a) as f64);
        }
    }
    if t.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .expect("usage: kernels POSES.csv [ROBOT] [PASSES] [ICSPA.json]");
    let robot_name = args.get(2).map_or("tho8", String::as_str);
    let passes: usize = args.get(3).map_or(15, |s| s.parse().expect("PASSES"));
    let robot = cdpr::model::load_robot(robot_name).expect("robot");
    // Loaded first, so that a bad file fails before the timings.
    let icspa: Option<Box<IcspaModel>> = args.get(4).map(|file| match SagPredictor::load(file) {
        Ok(SagPredictor::Icspa(m)) => m,
        Ok(other) => fail(&format!(
            "{file}: a {} model predicts per pose; icspa_cable needs an ICSPA model \
             (icspa or icspa-scaled)",
            other.name()
        )),
        Err(e) => fail(&e.to_string()),
    });
    let poses: Vec<Pose> = read_poses(path)
        .iter()
        .map(|p| Pose::from_slice(p).expect("finite pose"))
        .collect();
    let (n, m) = (robot.dof(), robot.cable_count());
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let load = Load::default();

    // Inputs of the later kernels, computed once (not timed).
    let mut ik = StraightIk::new(&robot);
    let mut cases = Vec::with_capacity(poses.len());
    for p in &poses {
        ik.compute(&robot, p).expect("pose");
        let mut w = vec![0.0; n];
        reduce_wrench(
            &robot,
            &external_wrench(&robot, &ik.rotation, &load),
            &mut w,
        );
        cases.push((
            ik.structure.clone(),
            w,
            ik.platform_point_m.clone(),
            ik.chord_m.clone(),
        ));
    }
    let tension = |method| {
        TensionSolver::new(
            TensionSettings {
                method,
                reference: TensionReference::Min,
            },
            n,
            m,
        )
    };
    let mut out = TensionSolution::new(m);
    let run_tension =
        |solver: &mut TensionSolver, out: &mut TensionSolution, a: usize, b: usize| {
            for (a, w, _, _) in &cases[a..b] {
                solver.reset_warm_start();
                let p = TensionProblem {
                    structure: a,
                    wrench: w,
                    tension_min_n: &lo,
                    tension_max_n: &hi,
                };
                solver.solve(black_box(&p), out);
                black_box(&out.tensions_n);
            }
        };

    // DSA tensions, chords and cable planes of the feasible poses, for TRDA and ICSPA.
    let mut dsa = tension(TensionMethod::Dsa);
    let mut cables = Vec::new();
    for (a, w, points, chords) in &cases {
        dsa.reset_warm_start();
        let p = TensionProblem {
            structure: a,
            wrench: w,
            tension_min_n: &lo,
            tension_max_n: &hi,
        };
        dsa.solve(&p, &mut out);
        if out.status == TensionStatus::Feasible {
            for (i, c) in robot.cables().iter().enumerate() {
                let plane = CablePlane::new(&c.anchor_m, &points[i], robot.gravity_m_s2())
                    .expect("cable plane");
                cables.push((i, chords[i], plane.x_m, plane.z_m, out.tensions_n[i]));
            }
        }
    }
    let solvers = cable_solvers(&robot, CableModel::Catenary);

    let mut results: Vec<(&str, (f64, f64))> = Vec::new();
    results.push((
        "straight_ik",
        time(passes, poses.len(), |a, b| {
            for p in &poses[a..b] {
                ik.compute(&robot, black_box(p)).unwrap();
                black_box(ik.structure[(0, 0)]);
            }
        }),
    ));
    let rotations: Vec<_> = poses.iter().map(Pose::rotation).collect();
    let mut w = vec![0.0; n];
    results.push((
        "gravity_wrench",
        time(passes, poses.len(), |a, b| {
            for r in &rotations[a..b] {
                reduce_wrench(
                    &robot,
                    &external_wrench(&robot, black_box(r), &load),
                    &mut w,
                );
                black_box(&w);
            }
        }),
    ));
    results.push((
        "dsa",
        time(passes, cases.len(), |a, b| {
            run_tension(&mut dsa, &mut out, a, b)
        }),
    ));
    let mut qpa = tension(TensionMethod::Qpa);
    results.push((
        "qpa",
        time(passes, cases.len(), |a, b| {
            run_tension(&mut qpa, &mut out, a, b)
        }),
    ));
    results.push((
        "trda_cable",
        time(passes, cables.len(), |a, b| {
            for &(i, _, x, z, tau) in &cables[a..b] {
                black_box(solvers[i].solve_tension(black_box(x), black_box(z), black_box(tau)));
            }
        }),
    ));
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Dsa,
            reference: TensionReference::Min,
        },
        cable: CableModel::Catenary,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        warm_start: false,
        surrogate: None,
        load,
    };
    let mut solver = Pipeline::new(&robot, settings);
    let mut report = solver.solve(&robot, &[0.0; 6]);
    let raw: Vec<[f64; 6]> = poses.iter().map(Pose::to_array).collect();
    results.push((
        "sag_ik_dsa_catenary",
        time(passes, raw.len(), |a, b| {
            for p in &raw[a..b] {
                solver.solve_into(&robot, black_box(p), &mut report);
                black_box(&report);
            }
        }),
    ));

    // ICSPA per cable: the IK pipeline's prediction call, on the same cables as TRDA.
    let icspa = icspa.map(|model| {
        let weights: Vec<f64> = solvers.iter().map(|s| s.params.weight_per_m_n).collect();
        let mut scratch = model.anfis.scratch();
        let timing = time(passes, cables.len(), |a, b| {
            for &(i, chord, x, z, tau) in &cables[a..b] {
                black_box(model.predict_weight(
                    black_box(chord),
                    black_box(x),
                    black_box(z),
                    black_box(tau),
                    black_box(weights[i]),
                    &mut scratch,
                ));
            }
        });
        (model.kind.name(), timing)
    });

    let mut json = format!(
        "{{\"robot\": \"{robot_name}\", \"cables\": {m}, \"poses\": {}, \"dsa_feasible\": {}, \
         \"passes\": {passes}, \"unit\": \"us per pose (trda_cable, icspa_cable: per cable)\", \
         \"statistic\": \"median over 64-unit blocks (poses; cables for trda_cable, \
         icspa_cable) of the mean per unit, one thread\", \
         \"kernels\": {{",
        poses.len(),
        cables.len() / m.max(1)
    );
    for (k, (name, (median, min))) in results.iter().enumerate() {
        if k > 0 {
            json.push_str(", ");
        }
        json.push_str(&format!(
            "\"{name}\": {{\"median_us\": {median:.4}, \"min_us\": {min:.4}}}"
        ));
    }
    match icspa {
        Some((kind, (median, min))) => json.push_str(&format!(
            ", \"icspa_cable\": {{\"median_us\": {median:.4}, \"min_us\": {min:.4}}}}}, \
             \"icspa_model\": \"{kind}\"}}"
        )),
        None => json.push_str(", \"icspa_cable\": \"n/a (no model file given)\"}}"),
    }
    println!("{json}");
}

fn fail(msg: &str) -> ! {
    eprintln!("kernels: {msg}");
    std::process::exit(2)
}
