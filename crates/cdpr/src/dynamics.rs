//! Rigid-body dynamics of the platform (SPEC §1, §3.8; thesis eq. 3.20), Newton–Euler with a
//! centre-of-mass offset, written at the platform origin `O_p` in the base frame B:
//!
//! ```text
//! M(x) v̇ + C(x, v) v = A τ + w,        v = [ṙ ; ω]  (ω in B)
//! ```
//! with `w` the external wrench ([`crate::statics::external_wrench`]): the cables plus the
//! external loads produce the platform's momentum rate.
//!
//! # Derivation
//! Let `p_c = R c` be the centre of mass relative to `O_p` (in B), `I_c` the inertia about the
//! COM in E and `I_c,B = R I_c Rᵀ`. The COM accelerates with
//! `a_c = r̈ + ω̇ × p_c + ω × (ω × p_c)`; Newton `m a_c = f` and Euler about the COM
//! `I_c,B ω̇ + ω × (I_c,B ω) = n_O − p_c × f` (moment about `O_p`: `n_O = n_c + p_c × f`) give
//!
//! ```text
//! M = [[ m I₃,      −m [p_c]× ],       I_O = I_c,B − m [p_c]×²   (parallel axis)
//!      [ m [p_c]×,   I_O      ]]
//! C v = [ m ω × (ω × p_c) ;  ω × (I_O ω) ]
//! ```
//! The second row of `C v` is `ω × (I_c,B ω) + m p_c × (ω × (ω × p_c))`, which equals
//! `ω × (I_O ω)` because `p × (ω × (ω × p)) = (ω·p)(p × ω) = −ω × (p × (p × ω))`.
//! `M` is symmetric (`[p]×ᵀ = −[p]×`) and positive definite (it is the kinetic-energy form
//! `T = ½ vᵀ M v = ½ m |ṙ + ω × p_c|² + ½ ωᵀ I_c,B ω`), and `vᵀ C v = ½ vᵀ Ṁ v`, so with no
//! gravity `d/dt (½ vᵀ M v) = vᵀ (A τ + w)`.
//!
//! # Reduced motion patterns
//! A robot whose pattern keeps only some rows (planar `1R2T`: fx, fz, my) uses those rows of
//! the full six-dimensional equations evaluated with the full twist; the other rows are the
//! reactions of the ideal constraints that keep the motion in the pattern. For `3T`, `1R2T`
//! and `2T` the twist components outside the pattern vanish identically, so the reduced
//! equations are `M_rr v̇_r + (C v)_r = A τ + w_r` (see [`reduce_matrix`]).

use nalgebra::{
    DMatrix, Matrix3, Matrix6, Quaternion, Rotation3, UnitQuaternion, Vector3, Vector6,
};

use crate::model::{Motion, Platform};
use crate::statics::{external_wrench, Load};
use crate::{Pose, Robot};

/// Mass properties of a rigid body in its own frame E.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass `m`, kg.
    pub mass_kg: f64,
    /// Centre of mass `c` in E, m.
    pub com_m: Vector3<f64>,
    /// Inertia `I_c` about the centre of mass, in E, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    p.cross_matrix()
}

impl RigidBody {
    /// The platform's mass properties.
    pub fn from_platform(platform: &Platform) -> RigidBody {
        RigidBody {
            mass_kg: platform.mass_kg,
            com_m: platform.com_m,
            inertia_kg_m2: platform.inertia_kg_m2,
        }
    }

    /// The platform plus the payload of `load` (a point mass at `O_p`, like its weight in
    /// [`crate::statics::external_wrench`]).
    pub fn for_robot(robot: &Robot, load: &Load) -> RigidBody {
        RigidBody::from_platform(robot.platform())
            .with_point_mass(load.payload_kg, Vector3::zeros())
    }

    /// This body rigidly joined with a point mass `m_p` at `p` (in E): mass `m + m_p`, COM
    /// `c' = (m c + m_p p)/(m + m_p)` and, by the parallel-axis theorem,
    /// `I' = I_c − m [c − c']×² − m_p [p − c']×²`. A zero mass returns `self`.
    pub fn with_point_mass(&self, mass_kg: f64, position_m: Vector3<f64>) -> RigidBody {
        if mass_kg == 0.0 {
            return *self;
        }
        let total = self.mass_kg + mass_kg;
        let com = (self.mass_kg * self.com_m + mass_kg * position_m) / total;
        let (d0, d1) = (skew(&(self.com_m - com)), skew(&(position_m - com)));
        RigidBody {
            mass_kg: total,
            com_m: com,
            inertia_kg_m2: self.inertia_kg_m2 - self.mass_kg * d0 * d0 - mass_kg * d1 * d1,
        }
    }

    /// `I_O = R I_c Rᵀ − m [p_c]×²`, the inertia about `O_p` in B.
    pub fn inertia_about_origin(&self, rotation: &Rotation3<f64>) -> Matrix3<f64> {
        let r = rotation.matrix();
        let pc = skew(&(rotation * self.com_m));
        r * self.inertia_kg_m2 * r.transpose() - self.mass_kg * pc * pc
    }

    /// The 6 × 6 mass matrix `M(x)` at `O_p` in B (symmetric positive definite).
    pub fn mass_matrix(&self, rotation: &Rotation3<f64>) -> Matrix6<f64> {
        let m = self.mass_kg;
        let pc = skew(&(rotation * self.com_m));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * pc));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * pc));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.inertia_about_origin(rotation));
        out
    }

    /// The Coriolis/centrifugal vector `C(x, v) v = [m ω × (ω × p_c) ; ω × (I_O ω)]`.
    pub fn coriolis(&self, rotation: &Rotation3<f64>, velocity: &Vector6<f64>) -> Vector6<f64> {
        let w = velocity.fixed_rows::<3>(3).into_owned();
        let pc = rotation * self.com_m;
        let f = self.mass_kg * w.cross(&w.cross(&pc));
        let n = w.cross(&(self.inertia_about_origin(rotation) * w));
        Vector6::new(f.x, f.y, f.z, n.x, n.y, n.z)
    }

    /// The momentum rate `M v̇ + C v`: the total wrench (cables + external) at `O_p` in B that
    /// produces the acceleration `v̇` at twist `v`.
    pub fn momentum_rate(
        &self,
        rotation: &Rotation3<f64>,
        velocity: &Vector6<f64>,
        acceleration: &Vector6<f64>,
    ) -> Vector6<f64> {
        self.mass_matrix(rotation) * acceleration + self.coriolis(rotation, velocity)
    }

    /// Forward dynamics of the free (6-DOF) body: `v̇ = M⁻¹ (w_total − C v)` for the total
    /// wrench `w_total = A τ + w` at `O_p` in B. `None` if `M` is not positive definite
    /// (non-physical mass properties: never for a validated robot with a payload ≥ 0).
    pub fn acceleration(
        &self,
        rotation: &Rotation3<f64>,
        velocity: &Vector6<f64>,
        total_wrench: &Vector6<f64>,
    ) -> Option<Vector6<f64>> {
        let rhs = total_wrench - self.coriolis(rotation, velocity);
        Some(self.mass_matrix(rotation).cholesky()?.solve(&rhs))
    }

    /// Forward dynamics restricted to a motion pattern: solves
    /// `M_rr v̇_r = w_r − (C v)_r` on the pattern's rows `r` and sets the other components of
    /// `v̇` to zero (ideal constraints). `velocity` is the full twist (zeros outside the
    /// pattern for `3T`, `1R2T`, `2T`). `None` if `M_rr` is not positive definite.
    pub fn acceleration_in_pattern(
        &self,
        motion: Motion,
        rotation: &Rotation3<f64>,
        velocity: &Vector6<f64>,
        total_wrench: &Vector6<f64>,
    ) -> Option<Vector6<f64>> {
        let rhs6 = total_wrench - self.coriolis(rotation, velocity);
        if motion == Motion::Spatial6 {
            // The whole matrix: the same factorisation on the stack.
            return Some(self.mass_matrix(rotation).cholesky()?.solve(&rhs6));
        }
        let rows = motion.rows();
        let mr = reduce_matrix(motion, &self.mass_matrix(rotation));
        let rhs = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&k| rhs6[k]));
        let sol = mr.cholesky()?.solve(&rhs);
        let mut out = Vector6::zeros();
        for (r, &k) in rows.iter().enumerate() {
            out[k] = sol[r];
        }
        Some(out)
    }

    /// Kinetic energy `T = ½ vᵀ M v`, J.
    pub fn kinetic_energy(&self, rotation: &Rotation3<f64>, velocity: &Vector6<f64>) -> f64 {
        0.5 * velocity.dot(&(self.mass_matrix(rotation) * velocity))
    }
}

/// The state of the platform for forward simulation: position of `O_p`, orientation and
/// twist `v = [ṙ ; ω]` (ω in B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformState {
    /// Position of `O_p` in B, m.
    pub position_m: Vector3<f64>,
    /// Orientation `R` as a unit quaternion.
    pub orientation: UnitQuaternion<f64>,
    /// Twist `[ṙ ; ω]`, m/s and rad/s.
    pub velocity: Vector6<f64>,
}

impl PlatformState {
    /// At rest at `pose`.
    pub fn at_rest(pose: &Pose) -> PlatformState {
        PlatformState {
            position_m: pose.position_m,
            orientation: UnitQuaternion::from_rotation_matrix(&pose.rotation()),
            velocity: Vector6::zeros(),
        }
    }

    /// The rotation matrix `R`.
    pub fn rotation(&self) -> Rotation3<f64> {
        self.orientation.to_rotation_matrix()
    }

    /// The pose (roll-pitch-yaw angles of `R`, SPEC §1).
    pub fn pose(&self) -> Pose {
        let (rx, ry, rz) = self.rotation().euler_angles();
        Pose {
            position_m: self.position_m,
            angles_rad: Vector3::new(rx, ry, rz),
        }
    }
}

/// `(ṙ, q̇, v̇)` of a state: `q̇ = ½ (0, ω) ⊗ q` (ω in B, `Ṙ = [ω]× R`).
type StateRate = (Vector3<f64>, Quaternion<f64>, Vector6<f64>);

impl RigidBody {
    /// One classical Runge–Kutta step of the platform's motion in `motion`'s pattern under
    /// the total wrench `wrench(t, state)` (cables + external, at `O_p` in B): `ṙ = v_lin`,
    /// `q̇ = ½ (0, ω) ⊗ q` (renormalised after the step), `v̇` from
    /// [`RigidBody::acceleration_in_pattern`]. The twist components outside the pattern
    /// stay as given (zero for `3T`, `1R2T`, `2T`). Deterministic; `None` if `M` is not
    /// positive definite.
    pub fn rk4_step(
        &self,
        motion: Motion,
        state: &PlatformState,
        t: f64,
        dt: f64,
        wrench: &mut dyn FnMut(f64, &PlatformState) -> Vector6<f64>,
    ) -> Option<PlatformState> {
        let first = wrench(t, state);
        self.rk4_step_from(motion, state, &first, t, dt, wrench)
    }

    /// [`RigidBody::rk4_step`] given the first stage's wrench `first = wrench(t, state)`
    /// (e.g. the wrench a caller evaluated at the end of the previous step): three more
    /// evaluations instead of four.
    pub fn rk4_step_from(
        &self,
        motion: Motion,
        state: &PlatformState,
        first: &Vector6<f64>,
        t: f64,
        dt: f64,
        wrench: &mut dyn FnMut(f64, &PlatformState) -> Vector6<f64>,
    ) -> Option<PlatformState> {
        let q0 = *state.orientation.quaternion();
        let derivative =
            |q: Quaternion<f64>, v: Vector6<f64>, w: &Vector6<f64>, rot: Rotation3<f64>| {
                let a = self.acceleration_in_pattern(motion, &rot, &v, w)?;
                let omega = Vector3::new(v[3], v[4], v[5]);
                let qd = Quaternion::from_parts(0.0, omega) * q * 0.5;
                Some((Vector3::new(v[0], v[1], v[2]), qd, a))
            };
        let mut rate =
            |t: f64, r: Vector3<f64>, q: Quaternion<f64>, v: Vector6<f64>| -> Option<StateRate> {
                let s = PlatformState {
                    position_m: r,
                    orientation: UnitQuaternion::from_quaternion(q),
                    velocity: v,
                };
                let w = wrench(t, &s);
                derivative(q, v, &w, s.rotation())
            };
        let (r0, v0, h) = (state.position_m, state.velocity, dt / 2.0);
        let k1: StateRate = derivative(q0, v0, first, state.rotation())?;
        let k2 = rate(t + h, r0 + k1.0 * h, q0 + k1.1 * h, v0 + k1.2 * h)?;
        let k3 = rate(t + h, r0 + k2.0 * h, q0 + k2.1 * h, v0 + k2.2 * h)?;
        let k4 = rate(t + dt, r0 + k3.0 * dt, q0 + k3.1 * dt, v0 + k3.2 * dt)?;
        let c = dt / 6.0;
        Some(PlatformState {
            position_m: r0 + (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * c,
            orientation: UnitQuaternion::from_quaternion(
                q0 + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * c,
            ),
            velocity: v0 + (k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2) * c,
        })
    }
}

/// The pattern's rows and columns of a 6 × 6 matrix (`n × n`).
pub fn reduce_matrix(motion: Motion, m6: &Matrix6<f64>) -> DMatrix<f64> {
    let rows = motion.rows();
    DMatrix::from_fn(rows.len(), rows.len(), |i, j| m6[(rows[i], rows[j])])
}

/// The wrench the cables must supply, `A τ = M v̇ + C v − w`, as six components at `O_p` in
/// B (reduce it with [`crate::statics::reduce_wrench`]). `w` is the external wrench of
/// `load` (gravity on platform and payload plus the extra wrench); the payload's mass also
/// enters `M` (see [`RigidBody::for_robot`]).
pub fn required_cable_wrench(
    robot: &Robot,
    load: &Load,
    rotation: &Rotation3<f64>,
    velocity: &Vector6<f64>,
    acceleration: &Vector6<f64>,
) -> Vector6<f64> {
    let body = RigidBody::for_robot(robot, load);
    body.momentum_rate(rotation, velocity, acceleration) - external_wrench(robot, rotation, load)
}
