//! The streaming safety policy (SPEC §4 `cdpr stream`, `cdpr::stream` docs): feasible
//! commands only, speed limit, watchdog hold, bad messages answered without stopping.

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::stream::{
    MessageError, MessageField, Rejection, StreamAnswer, StreamController, StreamMessage,
    StreamReason, StreamSettings, StreamStatus,
};
use cdpr::tension::{TensionMethod, TensionSettings, TensionStatus};
use cdpr::Robot;

fn ik_settings(cable: CableModel) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            ..Default::default()
        },
        cable,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        load: Default::default(),
        warm_start: true,
        surrogate: None,
    }
}

fn controller(robot: &Robot, speed: f64) -> StreamController {
    let settings = StreamSettings {
        max_cable_speed_m_s: speed,
        ..Default::default()
    };
    StreamController::new(robot, ik_settings(CableModel::Catenary), settings)
}

fn msg(seq: u64, t: f64, pose: [f64; 6]) -> StreamMessage {
    StreamMessage { seq, t, pose }
}

/// Circle of radius 0.5 m at z = 1 m, `n` nodes per turn.
fn circle(k: usize, n: usize) -> [f64; 6] {
    let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
    [0.5 * a.cos(), 0.5 * a.sin(), 1.0, 0.0, 0.0, 0.01 * a.sin()]
}

const HOME: [f64; 6] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
/// Infeasible for tho8 with qpa (checked in `infeasible_pose_holds_the_last_command`).
const INFEASIBLE: [f64; 6] = [2.0, 0.0, 1.0, 0.0, 0.0, 0.0];

fn in_bounds(robot: &Robot, a: &StreamAnswer) -> bool {
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    a.tension_n.len() == robot.cable_count()
        && a.tension_n
            .iter()
            .zip(lo.iter().zip(&hi))
            .all(|(t, (l, h))| *t >= l - 1e-6 && *t <= h + 1e-6)
        && a.length_m.iter().all(|l| l.is_finite() && *l > 0.0)
}

#[test]
fn circle_stream_matches_cold_ik() {
    let robot = builtin("tho8").unwrap();
    let mut ctl = controller(&robot, 1.0);
    let mut cold = Pipeline::new(
        &robot,
        PipelineSettings {
            warm_start: false,
            surrogate: None,
            ..ik_settings(CableModel::Catenary)
        },
    );
    let mut a = StreamAnswer::with_capacity(8);
    for k in 0..200 {
        let p = circle(k, 200);
        ctl.step(&msg(k as u64, 0.02 * k as f64, p), &mut a);
        assert_eq!(a.status, StreamStatus::Ok, "node {k}: {:?}", a.reason);
        assert!(!a.rate_limited && a.reason.is_none());
        assert_eq!(a.seq, Some(k as u64));
        let r = cold.solve(&robot, &p);
        assert_eq!(r.status, IkStatus::Ok);
        for (i, c) in r.cables.iter().enumerate() {
            assert!((a.length_m[i] - c.length_m).abs() < 1e-9);
            assert!((a.tension_n[i] - c.tension_n).abs() < 1e-6);
            assert!((a.sag_correction_m[i] - c.sag_correction_m).abs() < 1e-9);
            assert!(c.sag_correction_m > 0.0);
        }
    }
}

#[test]
fn nothing_to_command_before_the_first_feasible_pose() {
    let robot = builtin("tho8").unwrap();
    let mut ctl = controller(&robot, 1.0);
    let mut a = StreamAnswer::with_capacity(8);
    ctl.step(&msg(0, 0.0, INFEASIBLE), &mut a);
    assert_eq!(a.status, StreamStatus::Infeasible);
    assert!(a.length_m.is_empty() && a.tension_n.is_empty());
    ctl.hold(0.3, &mut a);
    assert_eq!(a.status, StreamStatus::Hold);
    assert!(a.length_m.is_empty());
    assert!(ctl.command().is_none());
}

#[test]
fn infeasible_pose_holds_the_last_command() {
    let robot = builtin("tho8").unwrap();
    let r = Pipeline::new(&robot, ik_settings(CableModel::Catenary)).solve(&robot, &INFEASIBLE);
    assert_eq!(r.status, IkStatus::Infeasible);
    let mut ctl = controller(&robot, 1.0);
    let mut a = StreamAnswer::with_capacity(8);
    ctl.step(&msg(0, 0.0, HOME), &mut a);
    let home = a.clone();
    ctl.step(&msg(1, 0.01, INFEASIBLE), &mut a);
    assert_eq!(a.status, StreamStatus::Infeasible);
    assert_eq!(
        a.reason,
        Some(StreamReason::Pose(Rejection::Tension(
            TensionStatus::Infeasible
        )))
    );
    assert_eq!(a.reason.unwrap().code(), "tension_infeasible");
    assert_eq!(a.seq, Some(1));
    assert_eq!(a.length_m, home.length_m);
    assert_eq!(a.tension_n, home.tension_n);
    assert!(in_bounds(&robot, &a));
    // The stream goes on.
    ctl.step(&msg(2, 0.02, circle(0, 100)), &mut a);
    assert_eq!(a.status, StreamStatus::Ok);
}

#[test]
fn bad_messages_get_errors_and_the_stream_goes_on() {
    let robot = builtin("tho8").unwrap();
    let mut ctl = controller(&robot, 1.0);
    let mut a = StreamAnswer::with_capacity(8);
    ctl.step(&msg(0, 1.0, HOME), &mut a);
    let home = a.length_m.clone();
    let nan = f64::NAN;
    let cases: Vec<(StreamMessage, &str)> = vec![
        (
            msg(1, 1.1, [nan, 0.0, 1.0, 0.0, 0.0, 0.0]),
            "pose_out_of_limits",
        ),
        (
            msg(2, 1.2, [1e300, 0.0, 1.0, 0.0, 0.0, 0.0]),
            "pose_out_of_limits",
        ),
        (
            msg(3, 1.3, [0.0, 0.0, 1.0, 0.0, 4.0, 0.0]),
            "pose_out_of_limits",
        ),
        (msg(4, f64::INFINITY, HOME), "time_out_of_range"),
        (msg(5, 1e300, HOME), "time_out_of_range"),
        (msg(6, 0.5, HOME), "non_monotonic_time"),
        (msg(7, 1.0, HOME), "non_monotonic_time"),
        (msg(8, 1e6, HOME), "time_jump"),
    ];
    for (m, code) in cases {
        ctl.step(&m, &mut a);
        assert_eq!(a.status, StreamStatus::Error, "{m:?}");
        assert_eq!(a.reason.map(|r| r.code()), Some(code), "{m:?}");
        assert_eq!(a.seq, Some(m.seq));
        assert_eq!(a.length_m, home, "{m:?}: the last command is held");
        assert!(!a.reason.unwrap().to_string().is_empty());
    }
    ctl.reject(Some(9), None, MessageError::WrongLength { got: 5 }, &mut a);
    assert_eq!(a.status, StreamStatus::Error);
    assert_eq!(a.reason.unwrap().code(), "wrong_length");
    assert!(a.t.is_nan());
    assert_eq!(a.length_m, home);
    ctl.reject(
        None,
        None,
        MessageError::MissingField(MessageField::Pose),
        &mut a,
    );
    assert_eq!(a.seq, None);
    assert_eq!(a.reason.unwrap().to_string(), "missing field `pose`");
    // Rejected stamps did not move the clock: t = 1.01 is accepted.
    ctl.step(&msg(10, 1.01, HOME), &mut a);
    assert_eq!(a.status, StreamStatus::Ok, "{:?}", a.reason);
}

#[test]
fn motion_pattern_components_must_be_zero() {
    let robot = builtin("planar4").unwrap();
    let mut ctl = StreamController::new(
        &robot,
        ik_settings(CableModel::Catenary),
        StreamSettings::default(),
    );
    let mut a = StreamAnswer::with_capacity(4);
    ctl.step(&msg(0, 0.0, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), &mut a);
    assert_eq!(a.status, StreamStatus::Ok, "{:?}", a.reason);
    ctl.step(&msg(1, 0.1, [0.0, 0.1, 1.0, 0.0, 0.0, 0.0]), &mut a);
    assert_eq!(
        a.reason,
        Some(StreamReason::NotInMotionPattern {
            component: 1,
            value: 0.1
        })
    );
    assert_eq!(a.length_m.len(), 4);
}

#[test]
fn speed_limit_moves_towards_the_target_with_feasible_commands() {
    let robot = builtin("tho8").unwrap();
    let speed = 0.5;
    let mut ctl = controller(&robot, speed);
    let mut cold = Pipeline::new(&robot, ik_settings(CableModel::Catenary));
    let mut a = StreamAnswer::with_capacity(8);
    ctl.step(&msg(0, 0.0, HOME), &mut a);
    let target = [0.8, -0.4, 1.3, 0.02, 0.0, 0.05];
    let mut prev = a.length_m.clone();
    let dt = 0.01;
    let mut limited = 0;
    for k in 1..400 {
        ctl.step(&msg(k, dt * k as f64, target), &mut a);
        assert_eq!(a.status, StreamStatus::Ok, "{:?}", a.reason);
        assert!(in_bounds(&robot, &a));
        let step = a
            .length_m
            .iter()
            .zip(&prev)
            .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
        assert!(step <= speed * dt * (1.0 + 1e-12), "step {step}");
        // The command is the IK of the commanded pose (consistent lengths and tensions).
        let p = *ctl.command_pose().unwrap();
        let r = cold.solve(&robot, &p);
        for (i, c) in r.cables.iter().enumerate() {
            assert!((a.length_m[i] - c.length_m).abs() < 1e-9);
        }
        if a.rate_limited {
            limited += 1;
        } else {
            assert_eq!(p, target);
            break;
        }
        prev = a.length_m.clone();
    }
    assert!(
        limited > 10,
        "the target was reached by limited steps ({limited})"
    );
    assert_eq!(ctl.command_pose(), Some(&target), "the target is reached");
}

#[test]
fn a_pause_does_not_allow_a_jump() {
    let robot = builtin("tho8").unwrap();
    let mut ctl = controller(&robot, 1.0);
    let watchdog = ctl.settings().watchdog_s;
    let mut a = StreamAnswer::with_capacity(8);
    ctl.step(&msg(0, 0.0, HOME), &mut a);
    let before = a.length_m.clone();
    ctl.hold(0.5, &mut a);
    assert_eq!(a.status, StreamStatus::Hold);
    assert_eq!(a.seq, None);
    assert_eq!(a.t, 0.0);
    assert_eq!(a.reason.unwrap().code(), "watchdog");
    assert_eq!(a.length_m, before);
    // 10 s later, 1 m away: only v·watchdog of motion.
    ctl.step(&msg(1, 10.0, [1.0, 0.0, 1.0, 0.0, 0.0, 0.0]), &mut a);
    assert!(a.rate_limited);
    let step = a
        .length_m
        .iter()
        .zip(&before)
        .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
    assert!(step <= watchdog * 1.0 * (1.0 + 1e-12) && step > 0.5 * watchdog);
}

/// Deterministic random stream (poses feasible or not, garbage, jittered and reversed stamps):
/// every answer carries a command within the tension bounds, and consecutive commands never
/// move a cable faster than allowed.
#[test]
fn random_streams_never_break_the_invariants() {
    let robot = builtin("tho8").unwrap();
    let speed = 1.0;
    let mut ctl = controller(&robot, speed);
    let watchdog = ctl.settings().watchdog_s;
    let mut a = StreamAnswer::with_capacity(8);
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut rnd = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut t = 0.0;
    let mut last: Option<(Vec<f64>, f64)> = None;
    let mut counts = [0usize; 4];
    for seq in 0..1500 {
        t += 0.002 + 0.01 * rnd();
        let stamp = if rnd() < 0.05 { t - 1.0 } else { t };
        let span = if rnd() < 0.1 { 6.0 } else { 1.5 };
        let pose = [
            span * (rnd() - 0.5),
            span * (rnd() - 0.5),
            0.5 + 2.0 * rnd(),
            0.2 * (rnd() - 0.5),
            0.2 * (rnd() - 0.5),
            0.4 * (rnd() - 0.5),
        ];
        if rnd() < 0.03 {
            ctl.hold(0.3, &mut a);
        } else {
            ctl.step(&msg(seq, stamp, pose), &mut a);
        }
        counts[a.status as usize] += 1;
        if a.length_m.is_empty() {
            continue;
        }
        assert!(in_bounds(&robot, &a), "{a:?}");
        if let Some((prev, prev_t)) = &last {
            if a.length_m != *prev {
                assert_eq!(a.status, StreamStatus::Ok);
                let dt = (a.t - prev_t).min(watchdog);
                let step = a
                    .length_m
                    .iter()
                    .zip(prev)
                    .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
                assert!(step <= speed * dt * (1.0 + 1e-12), "{step} > {speed}·{dt}");
            }
        }
        if a.status == StreamStatus::Ok {
            last = Some((a.length_m.clone(), a.t));
        }
    }
    assert!(
        counts.iter().all(|&c| c > 0),
        "every status occurs: {counts:?}"
    );
}

/// dsa's tension distribution jumps between LP vertices along a path, and the sag-corrected
/// lengths jump with it; at 10 kHz such a jump exceeds `V·Δt` even for a tiny pose step. The
/// limiter must then blend commands instead of standing still (regression: it used to stop
/// and let the target run away).
#[test]
fn dsa_stream_keeps_tracking_at_10_khz() {
    let robot = builtin("tho8").unwrap();
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Dsa,
            ..Default::default()
        },
        ..ik_settings(CableModel::Catenary)
    };
    let mut ctl = StreamController::new(&robot, settings, StreamSettings::default());
    let mut a = StreamAnswer::with_capacity(8);
    let mut prev: Option<Vec<f64>> = None;
    let mut max_lag = 0.0_f64;
    for seq in 0..3000 {
        let t = seq as f64 * 1e-4;
        let ang = 2.0 * std::f64::consts::PI * t / 4.0;
        let p = [0.5 * ang.cos(), 0.5 * ang.sin(), 1.0, 0.0, 0.0, 0.0];
        ctl.step(&msg(seq, t, p), &mut a);
        assert_eq!(a.status, StreamStatus::Ok);
        assert!(in_bounds(&robot, &a));
        if let Some(prev) = &prev {
            let step = a
                .length_m
                .iter()
                .zip(prev)
                .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
            assert!(step <= 1e-4 * (1.0 + 1e-9), "{step}");
        }
        let c = ctl.command_pose().unwrap();
        max_lag = max_lag.max((c[0] - p[0]).hypot(c[1] - p[1]));
        prev = Some(a.length_m.clone());
    }
    assert!(
        max_lag < 0.005,
        "the command follows the target: lag {max_lag} m"
    );
}
