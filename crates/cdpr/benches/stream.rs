//! Streaming-mode benchmark (issue "real-time streaming mode", item 4): latency of one
//! `StreamController::step` for `tho8` along a circle (radius 0.8 m at z = 1 m, 0.5 m/s,
//! below the 1 m/s cable speed limit), warm-started as in the stream. Target: ≤ 50 µs for
//! qpa + catenary.

use std::hint::black_box;

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::stream::{StreamAnswer, StreamController, StreamMessage, StreamSettings, StreamStatus};
use cdpr::tension::{TensionMethod, TensionSettings};
use criterion::{criterion_group, criterion_main, Criterion};

/// Message `seq` of a stream at `rate_hz` going round the circle in `nodes` messages.
fn message(seq: u64, nodes: u64, rate_hz: f64) -> StreamMessage {
    let a = 2.0 * std::f64::consts::PI * (seq % nodes) as f64 / nodes as f64;
    StreamMessage {
        seq,
        t: seq as f64 / rate_hz,
        pose: [0.8 * a.cos(), 0.8 * a.sin(), 1.0, 0.0, 0.0, 0.02 * a.sin()],
    }
}

fn bench_step(c: &mut Criterion) {
    let robot = builtin("tho8").unwrap();
    let mut g = c.benchmark_group("stream_step_tho8");
    // (label, method, cable, nodes per turn, rate): 100 Hz with 5 mm between poses, and
    // a 10 kHz stream at the same 0.5 m/s (50 µm between poses: warm starts go further).
    let (qpa, dsa) = (TensionMethod::Qpa, TensionMethod::Dsa);
    let (cat, ecat) = (CableModel::Catenary, CableModel::ElasticCatenary);
    for (label, method, cable, nodes, rate) in [
        ("qpa_catenary", qpa, cat, 1000, 100.0),
        ("qpa_catenary_10khz", qpa, cat, 100_000, 1e4),
        ("qpa_elastic_catenary", qpa, ecat, 1000, 100.0),
        ("dsa_catenary", dsa, cat, 1000, 100.0),
        ("qpa_straight", qpa, CableModel::Straight, 1000, 100.0),
    ] {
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
        let mut ctl = StreamController::new(&robot, ik, StreamSettings::default());
        let mut answer = StreamAnswer::with_capacity(robot.cable_count());
        let mut seq = 0;
        ctl.step(&message(seq, nodes, rate), &mut answer);
        assert_eq!(answer.status, StreamStatus::Ok);
        g.bench_function(label, |b| {
            b.iter(|| {
                seq += 1;
                ctl.step(black_box(&message(seq, nodes, rate)), &mut answer);
                debug_assert!(answer.status == StreamStatus::Ok && !answer.rate_limited);
                black_box(&answer);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
