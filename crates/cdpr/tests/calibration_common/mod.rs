//! Shared set-up of the calibration tests: desired poses, the robot as built and its
//! measurements, and comparisons of estimates with the truth.

#![allow(dead_code)]

use cdpr::calibration::synthetic::{measurements, perturbed_robot, Noise, Perturbation};
use cdpr::calibration::{Calibration, Measurement};
use cdpr::{Pose, Robot};

/// Deterministic uniform numbers (SplitMix64), independent of the library's.
pub struct Uniform(u64);

impl Uniform {
    pub fn new(seed: u64) -> Uniform {
        Uniform(seed)
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `n` desired poses in a box (half-widths `half` in x, y; `z0..z1`; angles ±`ang`), every
/// third one with a payload of `payload_kg`.
pub fn box_poses(
    n: usize,
    half: f64,
    z: (f64, f64),
    ang: f64,
    payload_kg: f64,
    seed: u64,
) -> Vec<(Pose, f64)> {
    let mut u = Uniform::new(seed);
    (0..n)
        .map(|j| {
            let q = [
                u.range(-half, half),
                u.range(-half, half),
                u.range(z.0, z.1),
                u.range(-ang, ang),
                u.range(-ang, ang),
                u.range(-ang, ang),
            ];
            let payload = if j % 3 == 2 { payload_kg } else { 0.0 };
            (Pose::from_slice(&q).unwrap(), payload)
        })
        .collect()
}

/// The robot as built from `nominal` and its noisy measurements at `poses`.
pub fn as_built(
    nominal: &Robot,
    perturbation: &Perturbation,
    poses: &[(Pose, f64)],
    noise: &Noise,
    seed: u64,
) -> (Robot, Vec<Measurement>) {
    let spec = perturbed_robot(nominal, perturbation, seed);
    let truth = Robot::from_spec(spec, "truth").unwrap();
    let meas = measurements(&truth, poses, noise, seed + 1);
    (truth, meas)
}

/// The true value of a reported parameter (by its name).
pub fn true_value(truth: &Robot, name: &str) -> f64 {
    let i: usize = name["cables[".len()..name.find(']').unwrap()]
        .parse()
        .unwrap();
    let c = &truth.cables()[i];
    let field = &name[name.find("].").unwrap() + 2..];
    let axis = |s: &str| match s {
        "x" => 0,
        "y" => 1,
        _ => 2,
    };
    if let Some(a) = field.strip_prefix("anchor_m.") {
        c.anchor_m[axis(a)]
    } else if let Some(a) = field.strip_prefix("attachment_m.") {
        c.attachment_m[axis(a)]
    } else if field == "length_offset_m" {
        c.length_offset_m
    } else if field == "axial_stiffness_n" {
        c.props.axial_stiffness_n().unwrap()
    } else if field == "linear_density_kg_per_m" {
        c.props.linear_density_kg_per_m
    } else {
        panic!("unknown parameter {name}")
    }
}

/// Normalised errors `(estimate − truth)/std` of every parameter, and the largest
/// absolute error relative to the nominal error `(nominal − truth)`.
pub fn normalised_errors(cal: &Calibration, truth: &Robot) -> Vec<(String, f64, f64)> {
    cal.report
        .parameters
        .iter()
        .map(|p| {
            let t = true_value(truth, &p.name);
            (p.name.clone(), (p.value - t) / p.std, p.value - t)
        })
        .collect()
}

/// `(rms, max)` of a list.
pub fn rms_max(v: &[f64]) -> (f64, f64) {
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    (rms, v.iter().fold(0.0_f64, |a, b| a.max(b.abs())))
}
