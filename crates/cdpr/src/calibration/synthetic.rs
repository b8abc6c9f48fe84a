//! Synthetic calibration data: a robot "as built" (the drawing perturbed) and the
//! measurements a tracker would take on it. Used by the tests, the `calibration`
//! experiment and the benchmark; deterministic for a seed.
//!
//! The robot is operated in a tensioned state, as a lab teaching poses does: at each
//! desired pose the winches are commanded with the *true* robot's coupled sag IK
//! (elastic catenary; QPA with `τ_ref = τ_min + 20 % of the range` at even and `τ_ref =
//! mid` at odd poses: a pretension well above `τ_min`, as a lab commands, so no cable is
//! near slack, and every cable's tension varies between measurements; a cable held at
//! `τ_min` by stiff neighbours goes slack for a fraction of a millimetre of length error,
//! which makes its measured poses hypersensitive), reported as winch commands (true
//! unstrained length − true offset). The platform then settles where the true robot's
//! forward problem puts it under the measurement's payload, and the "tracker" adds
//! Gaussian noise: on each position component, and as a rotation vector `δθ` with
//! independent components (`R_meas = exp([δθ]×) R_true`).

use anfis::SplitMix64;

use super::Measurement;
use crate::cable::CableModel;
use crate::kinematics::FkStatus;
use crate::pipeline::{IkStatus, Pipeline, PipelineSettings};
use crate::sag::{sagging_fk, CoupledSettings, Coupling, SagFkSettings};
use crate::statics::Load;
use crate::tension::{TensionMethod, TensionReference, TensionSettings};
use crate::{Pose, Robot, RobotSpec};

/// How far the robot as built is from its drawing: every number is the half-width of a
/// uniform distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Anchor coordinates, m. Default 5 mm.
    pub anchor_m: f64,
    /// Attachment coordinates, m. Default 0.
    pub attachment_m: f64,
    /// Winch zero offsets, m. Default 20 mm.
    pub length_offset_m: f64,
    /// Relative axial stiffness `EA` (its modulus). Default 10 %.
    pub axial_stiffness: f64,
    /// Relative linear density. Default 0.
    pub linear_density: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            anchor_m: 0.005,
            attachment_m: 0.0,
            length_offset_m: 0.02,
            axial_stiffness: 0.1,
            linear_density: 0.0,
        }
    }
}

/// Measurement noise (standard deviations of Gaussian noise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Per position component, m. Default 0.1 mm (a laser tracker over a few metres).
    pub position_m: f64,
    /// Per rotation-vector component, rad. Default 0.2 mrad.
    pub orientation_rad: f64,
}

impl Default for Noise {
    fn default() -> Self {
        Noise {
            position_m: 1e-4,
            orientation_rad: 2e-4,
        }
    }
}

impl Noise {
    /// `position_m` per position component and `position_m / ℓ` per rotation component (`ℓ`
    /// the robot's default orientation weight, its largest attachment radius): every weighted
    /// residual of [`super::calibrate`] then has the same variance, `position_m²`.
    pub fn matched(robot: &Robot, position_m: f64) -> Noise {
        Noise {
            position_m,
            orientation_rad: position_m / super::checks::default_weight(robot),
        }
    }
}

/// `n` desired poses on a Lissajous sweep, `t = 2πj/n`: `x = half_m cos 3t`,
/// `y = half_m sin 2t`, `z = z_m.0 + z_m.1 sin 5t` (centre, amplitude), the angles
/// `angle_rad · (sin 7t, cos 4t, sin 6t)`; every third pose with a payload of `payload_kg`.
/// Non-finite poses are left out.
pub fn lissajous_poses(
    n: usize,
    half_m: f64,
    z_m: (f64, f64),
    angle_rad: f64,
    payload_kg: f64,
) -> Vec<(Pose, f64)> {
    (0..n)
        .filter_map(|j| {
            let t = j as f64 / n as f64 * std::f64::consts::TAU;
            let q = [
                half_m * (3.0 * t).cos(),
                half_m * (2.0 * t).sin(),
                z_m.0 + z_m.1 * (5.0 * t).sin(),
                angle_rad * (7.0 * t).sin(),
                angle_rad * (4.0 * t).cos(),
                angle_rad * (6.0 * t).sin(),
            ];
            let payload = if j % 3 == 2 { payload_kg } else { 0.0 };
            Some((Pose::from_slice(&q).ok()?, payload))
        })
        .collect()
}

/// Gaussian samples by Box–Muller.
struct Gauss(SplitMix64);

impl Gauss {
    fn uniform(&mut self, half: f64) -> f64 {
        half * (2.0 * self.0.next_f64() - 1.0)
    }

    fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.0.next_f64();
        let u2 = self.0.next_f64();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The drawing `robot` perturbed by `p` (seeded): per-cable overrides in `[[cables]]`.
pub fn perturbed_robot(robot: &Robot, p: &Perturbation, seed: u64) -> RobotSpec {
    let mut g = Gauss(SplitMix64::new(seed));
    let mut spec = robot.spec().clone();
    for (i, c) in spec.cables.iter_mut().enumerate() {
        let props = robot.cables()[i].props;
        for k in 0..3 {
            c.anchor_m[k] += g.uniform(p.anchor_m);
        }
        for k in 0..3 {
            c.attachment_m[k] += g.uniform(p.attachment_m);
        }
        c.length_offset_m = Some(robot.cables()[i].length_offset_m + g.uniform(p.length_offset_m));
        let ea = g.uniform(p.axial_stiffness);
        if let Some(e) = props.youngs_modulus_pa {
            c.youngs_modulus_pa = Some(e * (1.0 + ea));
        }
        let rho = g.uniform(p.linear_density);
        if p.linear_density > 0.0 {
            c.linear_density_kg_per_m = Some(props.linear_density_kg_per_m * (1.0 + rho));
        }
    }
    spec
}

/// Measurements on `truth` at the desired `poses` (each with its payload, kg), with
/// `noise` (seeded). Poses where the true robot's IK or forward problem fails are skipped.
pub fn measurements(
    truth: &Robot,
    poses: &[(Pose, f64)],
    noise: &Noise,
    seed: u64,
) -> Vec<Measurement> {
    let mut g = Gauss(SplitMix64::new(seed));
    let mut out = Vec::with_capacity(poses.len());
    for (j, (pose, payload_kg)) in poses.iter().enumerate() {
        let reference = if j % 2 == 0 {
            let (lo, hi) = (truth.tension_min_n(), truth.tension_max_n());
            TensionReference::Given(
                (0..lo.len())
                    .map(|i| lo[i] + 0.2 * (hi[i] - lo[i]))
                    .collect(),
            )
        } else {
            TensionReference::Mid
        };
        let load = Load {
            payload_kg: *payload_kg,
            wrench: [0.0; 6],
        };
        let settings = PipelineSettings {
            tension: TensionSettings {
                method: TensionMethod::Qpa,
                reference,
            },
            cable: CableModel::ElasticCatenary,
            coupling: Coupling::Coupled,
            coupled: CoupledSettings::default(),
            load,
            ..PipelineSettings::default()
        };
        let report = Pipeline::new(truth, settings).solve(truth, &pose.to_array());
        if report.status != IkStatus::Ok {
            continue;
        }
        let lengths_m: Vec<f64> = report.cables.iter().map(|c| c.length_m).collect();
        let Ok(fk) = sagging_fk(
            truth,
            CableModel::ElasticCatenary,
            &lengths_m,
            &load,
            Some(pose),
            &SagFkSettings::default(),
        ) else {
            continue;
        };
        if fk.status != FkStatus::Converged {
            continue;
        }
        let rows = truth.motion().rows();
        let mut q = fk.pose.to_array();
        for (k, x) in q.iter_mut().enumerate().take(3) {
            if rows.contains(&k) {
                *x += noise.position_m * g.normal();
            }
        }
        let measured = if rows.len() == 6 {
            let d = nalgebra::Vector3::from_fn(|_, _| noise.orientation_rad * g.normal());
            let r = nalgebra::Rotation3::from_scaled_axis(d) * fk.pose.rotation();
            let (rx, ry, rz) = r.euler_angles();
            [q[0], q[1], q[2], rx, ry, rz]
        } else {
            for (k, x) in q.iter_mut().enumerate().skip(3) {
                if rows.contains(&k) {
                    *x += noise.orientation_rad * g.normal();
                }
            }
            q
        };
        let Ok(pose) = Pose::from_slice(&measured) else {
            continue;
        };
        out.push(Measurement {
            lengths_m,
            pose,
            payload_kg: *payload_kg,
        });
    }
    out
}
