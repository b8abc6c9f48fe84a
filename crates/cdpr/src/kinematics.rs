//! Straight-cable kinematics (SPEC §1, §3.1; thesis eqs. 3.1, 3.2, 3.8).
//!
//! `l_i = a_i − r − R b_i`, `L_s,i = |l_i|`, `u_i = l_i / L_s,i`, column i of `A` is
//! `[u_i ; (R b_i) × u_i]` restricted to the motion pattern's rows, and `J = −Aᵀ`.
//!
//! A cable over a guide pulley ([`pulley`], SPEC §7.3) starts its free span at the tangent
//! point `C_i` instead of `a_i`: `l_i = C_i − M_i`, `L_s,i = |l_i|` is the free span, and the
//! wrapped arc `r β` adds to the length, `L_i = r β + L_s,i`; `J = −Aᵀ` is still the exact
//! derivative of `L_i`.

mod forward;
pub mod pulley;

pub(crate) use forward::rotation_and_rate;
pub use forward::{
    default_guess, default_starts, forward_kinematics, forward_kinematics_from, local_fit,
    FkSettings, FkSolution, FkStatus,
};

use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3};

use crate::model::motion::POSE_COMPONENTS;
use crate::{PoseError, Robot};

/// A platform pose `[x, y, z, rx, ry, rz]`: position of `O_p` in B (m) and roll-pitch-yaw
/// angles about fixed axes (rad), `R = Rz(rz)·Ry(ry)·Rx(rx)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position of the platform origin in the base frame, m.
    pub position_m: Vector3<f64>,
    /// `[rx, ry, rz]`, rad.
    pub angles_rad: Vector3<f64>,
}

impl Pose {
    /// A pose from its six numbers, checked to be finite.
    pub fn from_slice(v: &[f64]) -> Result<Pose, PoseError> {
        if v.len() != 6 {
            return Err(PoseError::DimensionMismatch {
                expected: 6,
                got: v.len(),
            });
        }
        for (name, &x) in POSE_COMPONENTS.iter().zip(v) {
            if !x.is_finite() {
                return Err(PoseError::NotFinite {
                    component: name.to_string(),
                    value: x,
                });
            }
        }
        Ok(Pose {
            position_m: Vector3::new(v[0], v[1], v[2]),
            angles_rad: Vector3::new(v[3], v[4], v[5]),
        })
    }

    /// The six numbers.
    pub fn to_array(&self) -> [f64; 6] {
        let (p, a) = (self.position_m, self.angles_rad);
        [p.x, p.y, p.z, a.x, a.y, a.z]
    }

    /// The rotation `R = Rz(rz)·Ry(ry)·Rx(rx)`.
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_euler_angles(self.angles_rad.x, self.angles_rad.y, self.angles_rad.z)
    }

    /// Checks that the components the robot's motion pattern does not have are zero.
    pub fn check_for(&self, robot: &Robot) -> Result<(), PoseError> {
        let rows = robot.motion().rows();
        if rows.len() == 6 {
            return Ok(());
        }
        for (k, &x) in self.to_array().iter().enumerate() {
            if !rows.contains(&k) && x != 0.0 {
                return Err(PoseError::NotInMotionPattern {
                    component: POSE_COMPONENTS[k].to_string(),
                    value: x,
                    motion: robot.motion().name().to_string(),
                });
            }
        }
        Ok(())
    }
}

/// Results of straight-cable inverse kinematics, reused across poses (allocation-free after
/// [`StraightIk::new`]).
#[derive(Debug, Clone)]
pub struct StraightIk {
    /// `R b_i`, the attachment in B relative to `O_p`, m.
    pub rb: Vec<Vector3<f64>>,
    /// Platform points `M_i = r + R b_i` in B, m.
    pub platform_point_m: Vec<Vector3<f64>>,
    /// Cable vectors `l_i = a_i − M_i` (over a pulley: `C_i − M_i`), m.
    pub l: Vec<Vector3<f64>>,
    /// Chord lengths `L_s,i` (over a pulley: the free span `|C_i − M_i|`), m.
    pub chord_m: Vec<f64>,
    /// Unit vectors `u_i` (platform → anchor, or → tangent point).
    pub u: Vec<Vector3<f64>>,
    /// Where the straight free span starts: the anchor `a_i`, or the tangent point `C_i` on
    /// the cable's pulley, m.
    pub span_start_m: Vec<Vector3<f64>>,
    /// Wrapped arc `r β` on the cable's pulley (0 without one), m: the straight cable's
    /// length is `chord_m + wrap_m`.
    pub wrap_m: Vec<f64>,
    /// The straight geometry over each cable's pulley (`None` without one).
    pub pulley_geometry: Vec<Option<pulley::PulleyGeometry>>,
    /// Structure matrix `A`, `n × m` (rows of the motion pattern).
    pub structure: DMatrix<f64>,
    /// The rotation of the last pose.
    pub rotation: Rotation3<f64>,
    /// Per cable: the chord at or below which it has zero length, `1e-12 (1 + |a_i|)`, m.
    zero_length_m: Vec<f64>,
}

impl StraightIk {
    /// Buffers sized for `robot`.
    pub fn new(robot: &Robot) -> StraightIk {
        let m = robot.cable_count();
        StraightIk {
            rb: vec![Vector3::zeros(); m],
            platform_point_m: vec![Vector3::zeros(); m],
            l: vec![Vector3::zeros(); m],
            chord_m: vec![0.0; m],
            u: vec![Vector3::zeros(); m],
            span_start_m: robot.cables().iter().map(|c| c.anchor_m).collect(),
            wrap_m: vec![0.0; m],
            pulley_geometry: vec![None; m],
            structure: DMatrix::zeros(robot.dof(), m),
            rotation: Rotation3::identity(),
            zero_length_m: (robot.cables().iter())
                .map(|c| 1e-12 * (1.0 + c.anchor_m.norm()))
                .collect(),
        }
    }

    /// Computes `l_i`, `L_s,i`, `u_i` and `A` at `pose` (over pulleys: from the tangent
    /// points). Does not check the motion pattern (see [`Pose::check_for`]). A zero-length
    /// cable, or a platform point inside its pulley, is an error.
    pub fn compute(&mut self, robot: &Robot, pose: &Pose) -> Result<(), PoseError> {
        let rot = pose.rotation();
        self.rotation = rot;
        let rows = robot.motion().rows();
        let all_rows = rows == [0, 1, 2, 3, 4, 5];
        for (i, cable) in robot.cables().iter().enumerate() {
            let rb = rot * cable.attachment_m;
            let point = pose.position_m + rb;
            let (l, len) = match &cable.pulley {
                None => {
                    let l = cable.anchor_m - point;
                    (l, l.norm())
                }
                Some(p) => {
                    let g = pulley::pulley_geometry(p, &cable.anchor_m, &point)
                        .map_err(|_| PoseError::InsidePulley { cable: i })?;
                    self.span_start_m[i] = g.tangent_point_m;
                    self.wrap_m[i] = g.wrap_m;
                    self.pulley_geometry[i] = Some(g);
                    (g.direction * g.span_m, g.span_m)
                }
            };
            if len <= self.zero_length_m[i] {
                return Err(PoseError::ZeroLengthCable { cable: i });
            }
            let u = l / len;
            let mom = rb.cross(&u);
            let col = [u.x, u.y, u.z, mom.x, mom.y, mom.z];
            // Column i of the column-major `A` (n = the pattern's rows).
            let n = rows.len();
            let column = &mut self.structure.as_mut_slice()[i * n..(i + 1) * n];
            if all_rows {
                column.copy_from_slice(&col);
            } else {
                for (a, &k) in column.iter_mut().zip(rows) {
                    *a = col[k];
                }
            }
            self.rb[i] = rb;
            self.platform_point_m[i] = point;
            self.l[i] = l;
            self.chord_m[i] = len;
            self.u[i] = u;
        }
        Ok(())
    }

    /// The Jacobian `J = −Aᵀ` (`m × n`), `l̇ = J v` with `v` the pattern's velocity components.
    pub fn jacobian(&self) -> DMatrix<f64> {
        -self.structure.transpose()
    }
}

/// `E(α)` with `ω = E(α) α̇` for `R = Rz(γ) Ry(β) Rx(α₁)`, `α = [α₁, β, γ]`:
/// `E = [[cγ cβ, −sγ, 0], [sγ cβ, cγ, 0], [−sβ, 0, 1]]` (columns: `Rz Ry x̂`, `Rz ŷ`, `ẑ`).
pub fn euler_rate_matrix(angles_rad: &Vector3<f64>) -> Matrix3<f64> {
    let (sb, cb) = angles_rad.y.sin_cos();
    let (sg, cg) = angles_rad.z.sin_cos();
    Matrix3::new(cg * cb, -sg, 0.0, sg * cb, cg, 0.0, -sb, 0.0, 1.0)
}

/// `Ė = Σ_k ∂E/∂α_k α̇_k`, so that `ω̇ = E α̈ + Ė α̇`.
pub fn euler_rate_matrix_dot(
    angles_rad: &Vector3<f64>,
    rates_rad_s: &Vector3<f64>,
) -> Matrix3<f64> {
    let (sb, cb) = angles_rad.y.sin_cos();
    let (sg, cg) = angles_rad.z.sin_cos();
    let (db, dg) = (rates_rad_s.y, rates_rad_s.z);
    Matrix3::new(
        -sg * dg * cb - cg * sb * db,
        -cg * dg,
        0.0,
        cg * dg * cb - sg * sb * db,
        -sg * dg,
        0.0,
        -cb * db,
        0.0,
        0.0,
    )
}
