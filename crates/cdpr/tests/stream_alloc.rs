//! The stream controller's hot loop allocates nothing after the first message (issue
//! "real-time streaming mode", item 3): a counting global allocator (per thread, so the test
//! harness's own threads do not disturb the count) around N controller steps after warm-up.
//!
//! This measures the library step (`StreamController::step`/`reject`/`hold`: validation,
//! warm-started IK with qpa + catenary, speed limit, answer). The CLI's JSON parse and write
//! are measured by the CLI's own unit test (`commands::stream` tests).

use cdpr::cable::CableModel;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::stream::{
    MessageError, MessageField, StreamAnswer, StreamController, StreamMessage, StreamSettings,
    StreamStatus,
};
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr_testkit::alloc::{allocations, CountingAlloc};

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn controller(cable: CableModel, method: TensionMethod) -> StreamController {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let ik = PipelineSettings {
        tension: TensionSettings {
            method,
            ..Default::default()
        },
        cable,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        load: Default::default(),
        warm_start: true,
        surrogate: None,
    };
    StreamController::new(&robot, ik, StreamSettings::default())
}

fn circle(k: usize) -> [f64; 6] {
    let a = 2.0 * std::f64::consts::PI * k as f64 / 500.0;
    [0.8 * a.cos(), 0.8 * a.sin(), 1.0, 0.0, 0.0, 0.02 * a.sin()]
}

#[test]
fn controller_steps_allocate_nothing_after_the_first_message() {
    for (cable, method) in [
        (CableModel::Catenary, TensionMethod::Qpa),
        (CableModel::ElasticCatenary, TensionMethod::Qpa),
        (CableModel::Catenary, TensionMethod::Dsa),
        (CableModel::Straight, TensionMethod::Qpa),
    ] {
        let mut ctl = controller(cable, method);
        let mut a = StreamAnswer::with_capacity(8);
        ctl.step(
            &StreamMessage {
                seq: 0,
                t: 0.0,
                pose: circle(0),
            },
            &mut a,
        );
        assert_eq!(a.status, StreamStatus::Ok);
        let before = allocations();
        let mut ok = 0;
        for k in 1..=1000 {
            let m = StreamMessage {
                seq: k as u64,
                t: 0.01 * k as f64,
                pose: circle(k),
            };
            ctl.step(&m, &mut a);
            ok += usize::from(a.status == StreamStatus::Ok && !a.rate_limited);
        }
        assert_eq!(
            ok, 1000,
            "{cable:?} {method:?}: all steps are feasible, unlimited"
        );
        assert_eq!(
            allocations() - before,
            0,
            "{cable:?} {method:?}: feasible steps"
        );

        // Speed-limited steps (a far target), error steps, holds.
        let before = allocations();
        let mut limited = 0;
        for k in 1001..=1100 {
            let t = 0.01 * k as f64;
            let far = StreamMessage {
                seq: k as u64,
                t,
                pose: [-0.8, 0.5, 1.2, 0.0, 0.0, 0.0],
            };
            ctl.step(&far, &mut a);
            limited += usize::from(a.rate_limited);
            let bad = StreamMessage {
                seq: k as u64,
                t,
                pose: [1e300, 0.0, 1.0, 0.0, 0.0, 0.0],
            };
            ctl.step(&bad, &mut a);
            assert_eq!(a.status, StreamStatus::Error);
            ctl.reject(
                Some(k as u64),
                Some(t),
                MessageError::NotFinite(MessageField::Pose),
                &mut a,
            );
            ctl.hold(0.25, &mut a);
            assert_eq!(a.status, StreamStatus::Hold);
        }
        assert!(limited > 50, "{limited} limited steps");
        assert_eq!(
            allocations() - before,
            0,
            "{cable:?} {method:?}: limited/error/hold steps"
        );
    }
}

/// An infeasible pose costs the IK pipeline its status message (a `String`), nothing more.
#[test]
fn infeasible_steps_allocate_only_the_ik_message() {
    let mut ctl = controller(CableModel::Catenary, TensionMethod::Qpa);
    let mut a = StreamAnswer::with_capacity(8);
    let home = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    ctl.step(
        &StreamMessage {
            seq: 0,
            t: 0.0,
            pose: home,
        },
        &mut a,
    );
    let before = allocations();
    for k in 1..=100 {
        let m = StreamMessage {
            seq: k,
            t: 0.01 * k as f64,
            pose: [2.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        };
        ctl.step(&m, &mut a);
        assert_eq!(a.status, StreamStatus::Infeasible);
    }
    let per_step = (allocations() - before) as f64 / 100.0;
    assert!(
        per_step <= 2.0,
        "{per_step} allocations per infeasible step"
    );
}

/// The speed limiter's command blend (dsa at 10 kHz: the lengths jump with the LP vertex)
/// allocates nothing either (the run has speed-limited steps; which of the limiter's two
/// strategies each one took is not observable from outside).
#[test]
fn blended_rate_limited_steps_allocate_nothing() {
    let mut ctl = controller(CableModel::Catenary, TensionMethod::Dsa);
    let mut a = StreamAnswer::with_capacity(8);
    let msg = |seq: u64| {
        let t = seq as f64 * 1e-4;
        let ang = 2.0 * std::f64::consts::PI * t / 4.0;
        StreamMessage {
            seq,
            t,
            pose: [0.5 * ang.cos(), 0.5 * ang.sin(), 1.0, 0.0, 0.0, 0.0],
        }
    };
    ctl.step(&msg(0), &mut a);
    let before = allocations();
    let mut limited = 0;
    for seq in 1..=3000 {
        ctl.step(&msg(seq), &mut a);
        assert_eq!(a.status, StreamStatus::Ok);
        limited += usize::from(a.rate_limited);
    }
    assert!(limited > 0, "speed-limited steps occurred");
    assert_eq!(allocations() - before, 0);
}
