//! `in_domain` flags: inside the domain they are true; outside, the prediction is still
//! computed (finite, never clamped to the boundary) and flagged false.

mod surrogate_common;

use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::surrogate::{IcspaDomain, PoseBox, SagPredictor};
use std::sync::Arc;
use surrogate_common::shipped;

#[test]
fn icspa_domain_bounds() {
    let d = IcspaDomain::default();
    assert!(d.contains(5.0, -3.0, 200.0, 0.005));
    assert!(d.contains(0.5, 0.5, 1000.0, 0.002)); // vertical, at the corners
    assert!(d.contains(20.0, 0.0, 1000.0, 0.008));
    assert!(!d.contains(25.0, -3.0, 500.0, 0.005), "chord too long");
    assert!(!d.contains(0.4, -0.1, 500.0, 0.005), "chord too short");
    assert!(!d.contains(5.0, -3.0, 40.0, 0.005), "tension too low");
    assert!(!d.contains(5.0, -3.0, 1200.0, 0.005), "tension too high");
    assert!(!d.contains(5.0, -3.0, 200.0, 0.010), "diameter too large");
    assert!(!d.contains(5.0, -6.0, 200.0, 0.005), "|vertical| > chord");
    // w·L/τ = 4000·64e-6·9.81·20/60 = 0.84 > 0.2
    assert!(!d.contains(20.0, 0.0, 60.0, 0.008), "too slack");
    assert!(!d.contains(f64::NAN, 0.0, 200.0, 0.005));
}

#[test]
fn icspa_flags_but_still_predicts_outside() {
    let SagPredictor::Icspa(m) = shipped("icspa.json") else {
        panic!()
    };
    let mut s = m.anfis.scratch();
    let inside = m.predict(10.0, -4.0, 300.0, 0.005, &mut s);
    assert!(inside.in_domain);
    assert!(inside.sag_correction_m > 0.0);
    let outside = m.predict(30.0, -4.0, 300.0, 0.005, &mut s);
    assert!(!outside.in_domain);
    assert!(outside.sag_correction_m.is_finite());
    assert_ne!(outside.sag_correction_m, inside.sag_correction_m);
}

#[test]
fn cspa_flags_poses_outside_the_box() {
    let SagPredictor::Cspa(m) = shipped("cspa-tho8-qpa.json") else {
        panic!()
    };
    assert_eq!(m.pose_box, PoseBox::default());
    let mut s = m.models[0].scratch();
    let mut out = vec![0.0; 8];
    assert!(m.predict_into(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], &mut s, &mut out));
    assert!(out.iter().all(|v| v.is_finite() && *v > 0.0));
    assert!(!m.predict_into(&[0.0, 0.0, 2.0, 0.0, 0.0, 0.0], &mut s, &mut out));
    assert!(!m.predict_into(&[0.0, 0.0, 1.0, 0.1, 0.0, 0.0], &mut s, &mut out));
    assert!(out.iter().all(|v| v.is_finite()));
}

#[test]
fn ik_report_carries_the_flag() {
    let robot = builtin("tho8").unwrap();
    let settings = PipelineSettings {
        surrogate: Some(Arc::new(shipped("cspa-tho8-qpa.json"))),
        ..PipelineSettings::default()
    };
    let mut ik = Pipeline::new(&robot, settings);
    let r = ik.solve(&robot, &[0.2, 0.1, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Ok);
    assert_eq!(r.in_domain, Some(true));
    assert_eq!(r.cable_model, "cspa");
    let r = ik.solve(&robot, &[0.2, 0.1, 1.9, 0.0, 0.0, 0.0]);
    assert_eq!(r.in_domain, Some(false));
    // Without a surrogate there is no flag.
    let mut plain = Pipeline::new(&robot, PipelineSettings::default());
    assert_eq!(
        plain
            .solve(&robot, &[0.2, 0.1, 1.0, 0.0, 0.0, 0.0])
            .in_domain,
        None
    );
}

#[test]
fn cspa_for_another_robot_is_an_error_status() {
    let robot = builtin("planar4").unwrap();
    let settings = PipelineSettings {
        surrogate: Some(Arc::new(shipped("cspa-tho8-qpa.json"))),
        ..PipelineSettings::default()
    };
    let r = Pipeline::new(&robot, settings).solve(&robot, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Error);
    assert!(r.message.unwrap().contains("CSPA model has 8 cables"));
}
