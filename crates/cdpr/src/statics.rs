//! Wrenches applied to the platform by everything except the cables (SPEC §1):
//! `w = [f ; m]` in B at `O_p`.

use nalgebra::{Rotation3, Vector6};

use crate::Robot;

/// Loads on the platform besides its own weight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// A point mass at the platform origin `O_p`, kg (adds weight, no moment about `O_p`).
    pub payload_kg: f64,
    /// An extra wrench `[fx, fy, fz, mx, my, mz]` at `O_p` in B, N and N·m.
    pub wrench: [f64; 6],
}

/// The full six-component external wrench: gravity on the platform
/// (`f_g = m_p g`, `m_g = (R c) × f_g`), gravity on the payload, and the extra wrench.
pub fn external_wrench(robot: &Robot, rotation: &Rotation3<f64>, load: &Load) -> Vector6<f64> {
    let g = robot.gravity_m_s2();
    let f_platform = robot.platform().mass_kg * g;
    let m_platform = (rotation * robot.platform().com_m).cross(&f_platform);
    let f = f_platform + load.payload_kg * g;
    let w = load.wrench;
    Vector6::new(
        f.x + w[0],
        f.y + w[1],
        f.z + w[2],
        m_platform.x + w[3],
        m_platform.y + w[4],
        m_platform.z + w[5],
    )
}

/// Writes the rows of a six-component wrench that the robot's motion pattern keeps into `out`
/// (length `n`).
pub fn reduce_wrench(robot: &Robot, w6: &Vector6<f64>, out: &mut [f64]) {
    for (r, &k) in robot.motion().rows().iter().enumerate() {
        out[r] = w6[k];
    }
}
