//! The IK pipeline with a surrogate in place of the per-cable TRDA solve gives joint
//! commands within a fraction of a millimetre of TRDA (the thesis's decoupled pipeline).

mod surrogate_common;

use std::sync::Arc;

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::tension::{TensionMethod, TensionSettings};
use surrogate_common::shipped;

fn poses() -> Vec<[f64; 6]> {
    vec![
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.8, -0.6, 0.8, 0.03, -0.02, 0.01],
        [-1.0, 0.9, 1.5, -0.05, 0.04, -0.05],
        [0.5, 1.1, 0.7, 0.0, 0.05, 0.02],
    ]
}

fn compare(model: &str, method: TensionMethod, robot_name: &str, tol_m: f64) {
    let robot = builtin(robot_name).unwrap();
    let tension = TensionSettings {
        method,
        ..Default::default()
    };
    let truth = PipelineSettings {
        tension: tension.clone(),
        cable: CableModel::Catenary,
        ..PipelineSettings::default()
    };
    let surrogate = PipelineSettings {
        surrogate: Some(Arc::new(shipped(model))),
        ..truth.clone()
    };
    let mut a = Pipeline::new(&robot, truth);
    let mut b = Pipeline::new(&robot, surrogate);
    for p in poses() {
        let ra = a.solve(&robot, &p);
        let rb = b.solve(&robot, &p);
        assert_eq!(ra.status, IkStatus::Ok, "{p:?}");
        assert_eq!(rb.status, IkStatus::Ok, "{p:?}");
        assert_eq!(rb.in_domain, Some(true));
        for (ca, cb) in ra.cables.iter().zip(&rb.cables) {
            assert_eq!(ca.chord_m, cb.chord_m);
            assert_eq!(ca.tension_n, cb.tension_n);
            let err = (ca.length_m - cb.length_m).abs();
            assert!(
                err < tol_m,
                "{model} pose {p:?} cable {}: |ΔL0| = {err:.3e} m",
                ca.index
            );
            assert_eq!(cb.length_m, cb.chord_m + cb.sag_correction_m);
            assert!(cb.max_deflection_m.is_nan() && cb.tension_anchor_n.is_nan());
        }
        // The surrogate reports the straight-cable equilibrium residual.
        assert!(
            rb.equilibrium_residual < 1e-8,
            "{}",
            rb.equilibrium_residual
        );
    }
}

#[test]
fn ik_with_icspa_matches_trda() {
    compare("icspa.json", TensionMethod::Qpa, "tho8", 1e-4);
    compare("icspa-scaled.json", TensionMethod::Dsa, "tho8", 1e-5);
}

#[test]
fn ik_with_icspa_on_a_large_robot() {
    // large16: longer cables (up to ~14 m), 6 mm steel, tensions up to 2000 N: poses whose
    // tensions exceed the 1000 N ICSPA range are flagged; the others must match TRDA.
    let robot = builtin("large16").unwrap();
    let truth = PipelineSettings {
        cable: CableModel::Catenary,
        ..PipelineSettings::default()
    };
    let sur = PipelineSettings {
        surrogate: Some(Arc::new(shipped("icspa.json"))),
        ..truth.clone()
    };
    let (mut a, mut b) = (Pipeline::new(&robot, truth), Pipeline::new(&robot, sur));
    let p = [1.0, -2.0, 2.0, 0.0, 0.0, 0.0];
    let (ra, rb) = (a.solve(&robot, &p), b.solve(&robot, &p));
    assert_eq!(rb.status, IkStatus::Ok);
    for (ca, cb) in ra.cables.iter().zip(&rb.cables) {
        assert!((ca.length_m - cb.length_m).abs() < 1e-3);
    }
}

#[test]
fn ik_with_cspa_matches_trda() {
    compare("cspa-tho8-qpa.json", TensionMethod::Qpa, "tho8", 1e-3);
    compare("cspa-tho8-dsa.json", TensionMethod::Dsa, "tho8", 1e-3);
}
