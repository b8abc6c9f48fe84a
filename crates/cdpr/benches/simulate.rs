//! Dynamic-plant benchmark (issue #19 item 4): steps per second of `simulate` with the
//! closed-loop dynamic plant on tho8 (8 elastic-catenary cables, 1 ms steps = 1 kHz control),
//! the `elastic-trda` commands planned at every step included. The real-time factor is
//! `steps/s × 1 ms`. A circle of radius 0.25 m at (0, 0, 1) m, 0.5 m/s and 1 m/s²
//! (trapezoidal): 3.6 s simulated, ≈ 3 600 steps per iteration.

use std::hint::black_box;

use cdpr::model::builtin;
use cdpr::simulation::{simulate, Compensation, SimulationSettings};
use cdpr::trajectory::{Path, Sampling, TimeScaling, TimedPath, TrajectorySettings};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;

fn bench_dynamic(c: &mut Criterion) {
    let robot = builtin("tho8").unwrap();
    let path = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.25,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let ts = TrajectorySettings {
        time_scaling: TimeScaling::Trapezoidal {
            max_velocity_m_s: 0.5,
            max_acceleration_m_s2: 1.0,
        },
        ..Default::default()
    };
    let timed = TimedPath::new(&path, &ts).unwrap();
    let nodes = timed.sample(Sampling::Nodes(126)).unwrap();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    for (label, compensation) in [
        ("tho8_dynamic_elastic_trda", Compensation::ElasticTrda),
        ("tho8_dynamic_none", Compensation::None),
    ] {
        let settings = SimulationSettings {
            compensation,
            ..Default::default()
        };
        let steps = simulate(&robot, &timed, &nodes, &settings).unwrap().steps;
        assert!(steps > 3000, "{steps} steps");
        g.throughput(Throughput::Elements(steps as u64));
        g.bench_function(label, |b| {
            b.iter(|| simulate(&robot, black_box(&timed), &nodes, &settings).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench_dynamic);
criterion_main!(benches);
