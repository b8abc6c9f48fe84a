//! Synthetic calibration measurements for trying `cdpr calibrate` (the data of the README
//! example): a built-in robot as built (anchors ±5 mm, winch offsets ±20 mm, EA ±10 % from
//! its drawing, seeded), measured at `N` poses with 0.1 mm tracker noise. Writes the
//! measurements CSV (`l0,…,l{m-1},x,y,z,rx,ry,rz,payload_kg`) and, next to it, the robot as
//! built (`*.truth.toml`) to compare the calibrated file with.
//!
//! ```text
//! cargo run --release -p cdpr --example 08_calibration_data -- OUT.csv [ROBOT] [N] [SEED]
//! ```

use std::fmt::Write as _;

use cdpr::calibration::synthetic::{
    lissajous_poses, measurements, perturbed_robot, Noise, Perturbation,
};
use cdpr::model::builtin;
use cdpr::Robot;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .get(1)
        .expect("usage: 08_calibration_data OUT.csv [ROBOT] [N] [SEED]");
    let name = args.get(2).map_or("tho8", String::as_str);
    let n: usize = args.get(3).map_or(60, |s| s.parse().expect("N"));
    let seed: u64 = args.get(4).map_or(1, |s| s.parse().expect("SEED"));
    let nominal = builtin(name).expect("a built-in robot");
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), seed),
        "truth",
    )
    .expect("valid");
    // A Lissajous sweep through the central part of the anchors' footprint.
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for c in nominal.cables() {
        for k in 0..3 {
            lo[k] = lo[k].min(c.anchor_m[k]);
            hi[k] = hi[k].max(c.anchor_m[k]);
        }
    }
    let half = 0.25 * (hi[0] - lo[0]);
    let top = hi[2];
    let poses = lissajous_poses(n, half, (0.3 * top, 0.12 * top), 0.05, 30.0);
    let noise = Noise::matched(&nominal, 1e-4);
    let meas = measurements(&truth, &poses, &noise, seed + 1);
    let m = nominal.cable_count();
    let mut text = String::new();
    for i in 0..m {
        write!(text, "l{i},").unwrap();
    }
    text.push_str("x,y,z,rx,ry,rz,payload_kg\n");
    for r in &meas {
        let v: Vec<String> = (r.lengths_m.iter().chain(&r.pose.to_array()))
            .chain(std::iter::once(&r.payload_kg))
            .map(|x| format!("{x:?}"))
            .collect();
        text.push_str(&v.join(","));
        text.push('\n');
    }
    std::fs::write(out, text).expect("write the CSV");
    let truth_file = format!("{}.truth.toml", out.trim_end_matches(".csv"));
    std::fs::write(&truth_file, truth.to_toml()).expect("write the robot as built");
    eprintln!(
        "{} measurements → {out}; robot as built → {truth_file}",
        meas.len()
    );
}
