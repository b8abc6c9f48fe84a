//! The sag-aware pipelines' bounds and row independence (issue #21: the anchor-end tension
//! bound, F7): in every `ok` row with sagging cables the larger end tension (the anchor end
//! of a hanging cable) is within `tension_max_n` and the platform end within
//! `tension_min_n`, decoupled and coupled; a row's output is the same whatever row came
//! before it, failed rows included.

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::Robot;
use cdpr_testkit::Rng;

fn settings(method: TensionMethod, cable: CableModel, coupling: Coupling) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method,
            reference: TensionReference::Min,
        },
        cable,
        coupling,
        ..PipelineSettings::default()
    }
}

/// Random poses over the whole anchor box (many infeasible, many with a cable at a bound).
fn wide_poses(robot: &Robot, rng: &mut Rng, n: usize) -> Vec<[f64; 6]> {
    let (lo, hi) = robot.anchor_box();
    let rows = robot.motion().rows();
    (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for k in 0..3 {
                let (a, b) = if k == 2 && hi[2] - lo[2] < 1.0 {
                    (hi[2] - 0.9 * (hi[0] - lo[0]), hi[2] - 0.02)
                } else {
                    (lo[k], hi[k])
                };
                q[k] = rng.range(a, b);
            }
            for v in q.iter_mut().skip(3) {
                *v = rng.range(-0.1, 0.1);
            }
            for (k, v) in q.iter_mut().enumerate() {
                if !rows.contains(&k) {
                    *v = 0.0;
                }
            }
            q
        })
        .collect()
}

/// Checks the bounds of an `ok` row; returns whether some cable's larger end sits at its
/// upper bound (the bound was active).
fn check_bounds(robot: &Robot, r: &IkReport) -> bool {
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let mut active = false;
    for (k, c) in r.cables.iter().enumerate() {
        let tol = 1e-9 * (1.0 + hi[k]);
        let top = c.tension_n.max(c.tension_anchor_n);
        assert!(
            c.tension_n >= lo[k] - tol,
            "{:?}: cable {k} {}",
            r.pose,
            c.tension_n
        );
        assert!(
            top <= hi[k] + tol,
            "{:?} {:?} {:?}: cable {k} larger end {top} > {}",
            r.pose,
            r.tension_method,
            r.coupling,
            hi[k]
        );
        active |= c.tension_anchor_n > c.tension_n && top >= hi[k] - tol;
    }
    active
}

#[test]
fn ok_rows_keep_the_larger_end_within_tension_max() {
    let mut rng = Rng::new(21);
    let mut active = 0;
    let mut ok = 0;
    for name in ["tho8", "large16"] {
        let robot = builtin(name).unwrap();
        let poses = wide_poses(&robot, &mut rng, 400);
        for method in [TensionMethod::Dsa, TensionMethod::Qpa] {
            for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
                for coupling in [Coupling::Decoupled, Coupling::Coupled] {
                    let mut p = Pipeline::new(&robot, settings(method, model, coupling));
                    for q in &poses {
                        let r = p.solve(&robot, q);
                        if r.status == IkStatus::Ok {
                            ok += 1;
                            active += usize::from(check_bounds(&robot, &r));
                        }
                    }
                }
            }
        }
    }
    println!("{ok} ok rows, {active} with a larger end at tension_max_n");
    assert!(
        ok > 1000 && active > 20,
        "{ok} ok rows, {active} at the bound"
    );
}

/// Bitwise equality of two reports (NaN equal to NaN).
fn same(a: &IkReport, b: &IkReport) -> bool {
    let bits = |r: &IkReport| -> Vec<u64> {
        let mut v: Vec<u64> = r.pose.iter().map(|x| x.to_bits()).collect();
        v.push(r.equilibrium_residual.to_bits());
        v.push(r.iterations as u64);
        for c in &r.cables {
            v.extend(c.values().iter().map(|x| x.to_bits()));
        }
        v
    };
    a.status == b.status && a.message == b.message && bits(a) == bits(b)
}

#[test]
fn a_row_does_not_depend_on_the_row_before_it() {
    let mut rng = Rng::new(7);
    for name in ["camera4", "tho8", "planar4"] {
        let robot = builtin(name).unwrap();
        let poses = wide_poses(&robot, &mut rng, 60);
        for method in [TensionMethod::Dsa, TensionMethod::Qpa] {
            for coupling in [Coupling::Decoupled, Coupling::Coupled] {
                let s = settings(method, CableModel::Catenary, coupling);
                let mut after = Pipeline::new(&robot, s.clone());
                let mut failed = 0;
                for q in &poses {
                    let in_sequence = after.solve(&robot, q);
                    let alone = Pipeline::new(&robot, s.clone()).solve(&robot, q);
                    failed += usize::from(alone.status != IkStatus::Ok);
                    assert!(
                        same(&in_sequence, &alone),
                        "{name} {method} {coupling} at {q:?}:\n{in_sequence:?}\nvs\n{alone:?}"
                    );
                }
                assert!(failed > 0, "{name}: the poses include failing rows");
            }
        }
    }
}
