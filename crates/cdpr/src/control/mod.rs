//! The cable distributor (winch) and its joint controller, thesis Fig. 5.6 (SPEC §3.8).
//!
//! # Winch model (at the motor shaft)
//! Motor angle `θ` (rad, positive = paying cable out), drum angle `θ/N`, paid-out length
//! `ΔL0 = r_d θ / N` (see [`Winch`]). With the motor torque `u` and the cable tension `τ`:
//!
//! ```text
//! J θ̈ = u + τ r_d / N − b θ̇ − f_c sgn(θ̇)
//! ```
//! (`J` motor + drum inertia, `b` viscous, `f_c` Coulomb friction; the tension unwinds the
//! drum, so holding a cable takes `u = −τ r_d/N`). At `θ̇ = 0` the Coulomb term is the
//! set-valued stiction: the shaft stays at rest while `|u + τ r_d/N| ≤ f_c`.
//!
//! # Controller
//! A PD/PID position loop on the motor angle with feed-forward of the cable-tension torque,
//! the friction model at the reference velocity and the inertia torque:
//!
//! ```text
//! e = θ_ref − θ,   u = k_p e + k_d (θ̇_ref − θ̇) + k_i ∫e dt
//!                    − τ_ff r_d/N + b θ̇_ref + f_c sgn(θ̇_ref) + J θ̈_ref
//! ```
//! each feed-forward term switchable in [`Winch`], `u` clamped to the torque limit (and the
//! integral frozen while saturated: anti-windup). Without friction feed-forward a PD loop
//! tracking a ramp `θ̇_ref = ω` settles with the error `e = (b ω + f_c sgn ω)/k_p`; with it,
//! the error vanishes (tests/winch_control.rs).
//!
//! # Integration
//! [`WinchState::step`] holds `u` over the step `Δt` (zero-order hold, as a digital
//! controller does) and advances the shaft by semi-implicit Euler with implicit friction:
//! `p = J θ̇ₖ + Δt (u + τ r_d/N)`; if `|p| ≤ Δt f_c` the shaft sticks (`θ̇ₖ₊₁ = 0`), else
//! `θ̇ₖ₊₁ = (p − Δt f_c sgn p)/(J + Δt b)`; then `θₖ₊₁ = θₖ + Δt θ̇ₖ₊₁`. This is
//! unconditionally stable for the friction terms and never chatters at zero speed; the
//! controller gains need `Δt ≪ J/k_d` and `Δt ≪ √(J/k_p)` (0.1 ms is comfortable for the
//! defaults).

pub use crate::model::Winch;

/// The reference of one winch at one instant, at the motor shaft.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WinchReference {
    /// `θ_ref`, rad.
    pub angle_rad: f64,
    /// `θ̇_ref`, rad/s.
    pub velocity_rad_s: f64,
    /// `θ̈_ref`, rad/s².
    pub acceleration_rad_s2: f64,
}

impl WinchReference {
    /// The motor reference for a paid-out length `ΔL0` (m, relative to the home length), its
    /// rate (m/s) and acceleration (m/s²): every quantity times `N / r_d`.
    pub fn from_cable(winch: &Winch, paid_out_m: f64, speed_m_s: f64, accel_m_s2: f64) -> Self {
        let k = winch.gear_ratio / winch.drum_radius_m;
        WinchReference {
            angle_rad: k * paid_out_m,
            velocity_rad_s: k * speed_m_s,
            acceleration_rad_s2: k * accel_m_s2,
        }
    }
}

/// The longest control period (and integration step) that still resolves the position loop,
/// s: `min(J/k_d, √(J/k_p))` over the gains that are set (`+∞` without a position loop).
/// The module docs ask for `Δt ≪` both; a longer step does not simulate the controller at
/// all (`simulate --step-s=1e300` reported ok rows with 1 m errors, issue 21).
pub fn max_control_period_s(winch: &Winch) -> f64 {
    let j = winch.inertia_kg_m2;
    let mut limit = f64::INFINITY;
    if winch.kd_n_m_s_per_rad > 0.0 {
        limit = limit.min(j / winch.kd_n_m_s_per_rad);
    }
    if winch.kp_n_m_per_rad > 0.0 {
        limit = limit.min((j / winch.kp_n_m_per_rad).sqrt());
    }
    limit
}

/// Friction torque `b θ̇ + f_c sgn(θ̇)` opposing the motion (`sgn 0 = 0`), N·m.
pub fn friction_torque(winch: &Winch, velocity_rad_s: f64) -> f64 {
    let s = if velocity_rad_s > 0.0 {
        1.0
    } else if velocity_rad_s < 0.0 {
        -1.0
    } else {
        0.0
    };
    winch.viscous_friction_n_m_s_per_rad * velocity_rad_s + winch.coulomb_friction_n_m * s
}

/// The state of one winch and its controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WinchState {
    /// Motor angle `θ`, rad (0 at the home length).
    pub angle_rad: f64,
    /// Motor speed `θ̇`, rad/s.
    pub velocity_rad_s: f64,
    /// Integral of the position error `∫e dt`, rad·s.
    pub error_integral_rad_s: f64,
}

/// What one [`WinchState::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchStep {
    /// Motor torque `u` applied over the step (after the limit), N·m.
    pub torque_n_m: f64,
    /// Whether the torque limit clipped `u`.
    pub saturated: bool,
    /// Position error `e = θ_ref − θ` at the start of the step, rad.
    pub error_rad: f64,
}

impl WinchState {
    /// At rest at `angle_rad`, integral zero.
    pub fn at_rest(angle_rad: f64) -> WinchState {
        WinchState {
            angle_rad,
            ..WinchState::default()
        }
    }

    /// Paid-out length relative to home, `r_d θ / N`, m.
    pub fn paid_out_m(&self, winch: &Winch) -> f64 {
        winch.paid_out_m(self.angle_rad)
    }

    /// The controller's torque (before the limit) for `reference` with the feed-forward
    /// tension `tension_ff_n` (N; e.g. the planned tension of inverse dynamics).
    pub fn control_torque(
        &self,
        winch: &Winch,
        reference: &WinchReference,
        tension_ff_n: f64,
    ) -> f64 {
        let e = reference.angle_rad - self.angle_rad;
        let de = reference.velocity_rad_s - self.velocity_rad_s;
        let mut u = winch.kp_n_m_per_rad * e
            + winch.kd_n_m_s_per_rad * de
            + winch.ki_n_m_per_rad_s * self.error_integral_rad_s;
        if winch.feedforward_tension {
            u -= winch.tension_torque_n_m(tension_ff_n);
        }
        if winch.feedforward_friction {
            u += friction_torque(winch, reference.velocity_rad_s);
        }
        if winch.feedforward_inertia {
            u += winch.inertia_kg_m2 * reference.acceleration_rad_s2;
        }
        u
    }

    /// One control period: computes the torque from the current state, holds it for `dt`
    /// while the actual cable tension is `tension_n`, and advances the shaft (see the module
    /// docs). `dt` in s (> 0).
    pub fn step(
        &mut self,
        winch: &Winch,
        reference: &WinchReference,
        tension_ff_n: f64,
        tension_n: f64,
        dt: f64,
    ) -> WinchStep {
        let error = reference.angle_rad - self.angle_rad;
        let raw = self.control_torque(winch, reference, tension_ff_n);
        let (torque, saturated) = match winch.torque_limit_n_m {
            Some(limit) if raw.abs() > limit => (limit.copysign(raw), true),
            _ => (raw, false),
        };
        if !saturated {
            self.error_integral_rad_s += error * dt;
        }
        self.advance(winch, torque, tension_n, dt);
        WinchStep {
            torque_n_m: torque,
            saturated,
            error_rad: error,
        }
    }

    /// Advances the winch alone (no controller) by `dt` under the motor torque `torque_n_m`
    /// and the cable tension `tension_n`: semi-implicit Euler with implicit friction.
    pub fn advance(&mut self, winch: &Winch, torque_n_m: f64, tension_n: f64, dt: f64) {
        let j = winch.inertia_kg_m2;
        let drive = torque_n_m + winch.tension_torque_n_m(tension_n);
        let p = j * self.velocity_rad_s + dt * drive;
        let stick = dt * winch.coulomb_friction_n_m;
        self.velocity_rad_s = if p.abs() <= stick {
            0.0
        } else {
            (p - stick.copysign(p)) / (j + dt * winch.viscous_friction_n_m_s_per_rad)
        };
        self.angle_rad += dt * self.velocity_rad_s;
    }
}
