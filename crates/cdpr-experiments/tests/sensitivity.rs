//! The sensitivity study's physics on a tiny sweep: sag grows with cable diameter (steel, same
//! tensions), dyneema sags less than steel of the same diameter, sag grows with frame size,
//! and on a large frame the compensations order as expected.

use cdpr::model::builtin;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr_experiments::sensitivity::{
    measure, scaled, scaled_circle, settings, with_cable, Factor, FactorLevel, Level, Setting,
    THO8_FRAME_M,
};

fn setting(frame_m: f64, material: &str, diameter_m: f64, nodes: usize) -> Setting {
    let tho8 = builtin("tho8").unwrap().spec().clone();
    let spec = with_cable(&scaled(&tho8, frame_m / THO8_FRAME_M), material, diameter_m);
    let mut circle = scaled_circle(frame_m);
    circle.nodes = nodes;
    Setting {
        robot: "scaled".into(),
        spec,
        circle,
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        payload_kg: 0.0,
        factor: FactorLevel {
            factor: Factor::FrameM,
            level: Level::Number(frame_m),
        },
        second: None,
    }
}

fn sag(frame_m: f64, material: &str, diameter_m: f64) -> f64 {
    let m = measure(&setting(frame_m, material, diameter_m, 8), false).unwrap();
    assert_eq!(m.feasible_fraction, 1.0);
    assert!(
        m.error_max_m.iter().all(|e| e.is_nan()),
        "no plant asked for"
    );
    m.sag_max_m
}

#[test]
fn sag_grows_with_steel_diameter() {
    let s: Vec<f64> = [0.002, 0.004, 0.006, 0.008]
        .iter()
        .map(|&d| sag(5.0, "steel", d))
        .collect();
    assert!(s.windows(2).all(|w| w[1] > w[0]), "{s:?}");
    assert!(s[0] > 0.0);
}

#[test]
fn dyneema_sags_less_than_steel_and_stretches_more() {
    for d in [0.004, 0.008] {
        let steel = measure(&setting(5.0, "steel", d, 8), false).unwrap();
        let dyneema = measure(&setting(5.0, "dyneema", d, 8), false).unwrap();
        assert!(dyneema.sag_max_m < steel.sag_max_m, "d = {d}");
        assert!(dyneema.elongation_max_m > steel.elongation_max_m, "d = {d}");
    }
}

#[test]
fn sag_grows_with_frame_size_faster_than_stretch() {
    let small = measure(&setting(4.0, "steel", 0.005, 8), false).unwrap();
    let large = measure(&setting(16.0, "steel", 0.005, 8), false).unwrap();
    assert!(large.sag_max_m > 16.0 * small.sag_max_m, "sag ~ span²");
    assert!(large.elongation_max_m < 8.0 * small.elongation_max_m);
}

#[test]
fn compensations_order_on_a_large_frame() {
    let m = measure(&setting(16.0, "steel", 0.005, 6), true).unwrap();
    let [none, trda, elastic, coupled] = m.error_max_m;
    assert!(
        trda < none && elastic < trda && coupled < elastic,
        "{:?}",
        m.error_max_m
    );
    assert!(coupled < 1e-4);
}

#[test]
fn the_study_covers_every_factor() {
    let all = settings().unwrap();
    for f in Factor::ALL {
        let swept = all.iter().any(|s| s.factor.factor == f)
            || all.iter().any(|s| s.second_level(f).is_some());
        assert!(swept, "{f}");
    }
    assert!(
        all.iter()
            .any(|s| s.factor.factor == Factor::FrameM
                && s.second_level(Factor::DiameterMm).is_some())
    );
    assert!(all.iter().all(|s| s.circle.nodes < 126));
}
