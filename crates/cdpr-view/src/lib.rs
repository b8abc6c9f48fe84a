//! A 3D view of a cable robot with its sagging cables, as one self-contained HTML file that
//! works offline (three.js r170, MIT, vendored in `assets/three/` and embedded in the page).
//!
//! [`SceneBuilder`] turns nodes (a pose and the platform-end tensions) into a [`Scene`]:
//! each cable is solved for its tension with the chosen cable model and its curve sampled
//! by the library ([`cdpr::cable::CableSolver::sample_curve`]); [`page::html`] writes the
//! page, [`page::iframe`] embeds it in another page (the experiment report).
//!
//! Data format `cdpr-view/1` (the JSON [`SceneMeta`] in the page, arrays base64 of
//! little-endian `f32`/`u8`, `n` nodes, `m` cables, `K` curve points):
//!
//! | array | shape | holds |
//! |---|---|---|
//! | `time_s` | n | node times (absent: untimed) |
//! | `pose` | n × 6 | `x, y, z, rx, ry, rz` (`R = Rz·Ry·Rx`) |
//! | `end_m` | n × m × 3 | platform points `M_i = r + R b_i` |
//! | `curve` | n × m × (K − 2) × 2 | interior curve points as chord coordinates `(t, δ)` ([`scene`]) |
//! | `cable` | n × m × 7 | [`CABLE_FIELDS`]: `L0`, sag, max deflection, `τ`, `τ_a`, `H`, `V` |
//! | `cable_status` | n × m | cable status code ([`SceneMeta::cable_status_names`]) |
//! | `node_status` | n | `ok`, `infeasible`, `error` |
//! | `pulley` | n × m × 5 | [`PULLEY_FIELDS`]: swivel `û`, tangent angle `φ`, span `L0` (robots with pulleys only) |
//!
//! **Guide pulleys** (SPEC §7.3, [`pulley`]): a cable over a pulley ([`CableMeta::pulley`])
//! is solved over it by the library, given its platform-end tension; the page draws the
//! pulley (a disc in its plane `span(û, e)`, under the cable's centre line at radius `r`,
//! swivelling per node), a lead-in of `4 r` along the swivel axis into the entry point `A`,
//! the wrapped arc from `A` to the tangent point `C`, and the free span from `C`, whose
//! `(t, δ)` are chord coordinates relative to `C`; cables no thicker than a quarter of the
//! smallest pulley radius. `length_m` is then the whole unstrained
//! length from `A`, `sag_correction_m`, `max_deflection_m` and the tensions the free span's;
//! the tooltip adds the wrap `r (π − φ)`. A robot without pulleys gets the page it got
//! before pulleys were drawn, byte for byte: no `pulley` array, and the view script without
//! its pulley parts ([`page`]).

#![warn(missing_docs)]

mod encode;
pub mod page;
pub mod pulley;
pub mod scene;

pub use encode::{base64, base64_f32};
pub use pulley::{circle_point, PulleyMeta, PULLEY_FIELDS};
pub use scene::{
    chord_normal, exaggerated, CableMeta, NodeInput, Scene, SceneBuilder, SceneLabels, SceneMeta,
    SceneSettings, SceneSummary, CABLE_FIELDS, NOT_SOLVED,
};

/// Why a view cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ViewError {
    /// `curve_points` outside 3..=257.
    #[error("curve points: expected 3 to 257, got {got}")]
    CurvePoints {
        /// The value given.
        got: usize,
    },
    /// The robot's gravity vector is not finite.
    #[error("the robot's gravity is not finite")]
    Gravity,
}
