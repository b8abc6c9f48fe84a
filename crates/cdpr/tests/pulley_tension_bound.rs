//! `tension_max_n` bounds the larger end of a sagging cable over a guide pulley too (issue 16):
//! over a pulley the winch sees the free span's anchor-end tension `τ_a` at the tangent point
//! (constant round the frictionless pulley). At a pose whose platform-end tensions are within
//! the bound but some `τ_a` is not, the decoupled and coupled pipelines either lower that
//! cable's tension until its larger end is within the bound or report the row infeasible —
//! as they do for the same robot without pulleys.

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::Robot;

const THO8_PULLEYS: &str = include_str!("../../../examples/robots/tho8-pulleys.toml");
const THO8_TOML: &str = include_str!("../src/model/builtin/tho8.toml");

fn settings(cable: CableModel, coupling: Coupling) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        cable,
        coupling,
        ..PipelineSettings::default()
    }
}

/// The robot of `text` with `tension_max_n` replaced by `max_n`.
fn with_tension_max(text: &str, from: f64, max_n: f64, name: &str) -> Robot {
    let old = format!("tension_max_n = {from:?}");
    assert!(text.contains(&old), "{name}: no `{old}`");
    let text = text.replace(&old, &format!("tension_max_n = {max_n:?}"));
    Robot::from_toml(&text, name).unwrap()
}

/// The largest platform-end and anchor-end tensions of an `ok` row.
fn tops(r: &IkReport) -> (f64, f64) {
    assert_eq!(r.status, IkStatus::Ok, "{:?}", r.message);
    let t = r.cables.iter().fold(0.0_f64, |m, c| m.max(c.tension_n));
    let ta = r
        .cables
        .iter()
        .fold(0.0_f64, |m, c| m.max(c.tension_anchor_n));
    (t, ta)
}

/// What a row with the lowered bound `max_n` reports: `ok` with every larger end within it
/// (true), or `infeasible` because of it (false): decoupled, no distribution within the
/// tightened bounds; coupled, the tension method on the tightened bounds.
fn bounded(r: &IkReport, max_n: f64) -> bool {
    match r.status {
        IkStatus::Ok => {
            for (k, c) in r.cables.iter().enumerate() {
                let top = c.tension_n.max(c.tension_anchor_n);
                assert!(
                    top <= max_n * (1.0 + 1e-9),
                    "cable {k}: larger end {top} N > {max_n} N ({:?})",
                    r.pose
                );
            }
            true
        }
        IkStatus::Infeasible => {
            let msg = r.message.as_deref().unwrap_or("");
            let why = match r.coupling {
                Coupling::Decoupled => "tension_max_n",
                Coupling::Coupled => "tension method infeasible",
            };
            assert!(msg.contains(why), "{msg}");
            false
        }
        s => panic!("{s:?}: {:?}", r.message),
    }
}

#[test]
fn the_anchor_end_over_a_pulley_is_bounded_like_without_pulleys() {
    let poses = [
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.8, -0.6, 1.4, 0.05, 0.0, 0.1],
    ];
    let plain = builtin("tho8").unwrap();
    let over = Robot::from_toml(THO8_PULLEYS, "tho8-pulleys").unwrap();
    let mut seen = [0usize; 2];
    for cable in [CableModel::Catenary, CableModel::ElasticCatenary] {
        for coupling in [Coupling::Decoupled, Coupling::Coupled] {
            for pose in &poses {
                let mut outcome = Vec::new();
                let robots = [
                    (&plain, THO8_TOML, "tho8"),
                    (&over, THO8_PULLEYS, "tho8-pulleys"),
                ];
                for (robot, text, label) in robots {
                    let s = settings(cable, coupling);
                    let (t, ta) = tops(&Pipeline::new(robot, s.clone()).solve(robot, pose));
                    assert!(ta > t + 1.0, "{label}: the anchor end carries the weight");
                    // Platform ends within, the largest anchor end not.
                    let max_n = 0.5 * (t + ta);
                    let low = with_tension_max(text, 1000.0, max_n, label);
                    let r = Pipeline::new(&low, s).solve(&low, pose);
                    let ok = bounded(&r, max_n);
                    seen[usize::from(ok)] += 1;
                    outcome.push(ok);
                }
                // The pulleys move the tensions by ~0.1 N: the same outcome either way.
                assert_eq!(outcome[0], outcome[1], "{cable} {coupling} {pose:?}");
            }
        }
    }
    // Both outcomes occur.
    assert!(seen[0] > 0 && seen[1] > 0, "{seen:?}");
}
