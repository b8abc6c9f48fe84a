//! Decoding a scene's arrays, shared by the integration tests.

#![allow(dead_code)] // each test file uses its part

use base64::Engine;
use nalgebra::Vector3;

use cdpr::cable::CableModel;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::tension::{TensionReference, TensionSettings};
use cdpr::Robot;
use cdpr_view::{NodeInput, Scene, SceneBuilder, SceneLabels, SceneSettings};

pub fn bytes(b64: &str) -> Vec<u8> {
    base64::engine::general_purpose::STANDARD
        .decode(b64)
        .expect("valid base64")
}

pub fn f32s(b64: &str) -> Vec<f64> {
    bytes(b64)
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
        .collect()
}

/// The decoded arrays of a scene.
pub struct Decoded {
    pub pose: Vec<f64>,
    pub end: Vec<f64>,
    pub curve: Vec<f64>,
    pub cable: Vec<f64>,
    pub cable_status: Vec<u8>,
    pub node_status: Vec<u8>,
    /// Empty for a robot without pulleys.
    pub pulley: Vec<f64>,
}

pub fn decode(scene: &Scene) -> Decoded {
    let a = &scene.meta().arrays;
    Decoded {
        pose: f32s(&a.pose),
        end: f32s(&a.end_m),
        curve: f32s(&a.curve),
        cable: f32s(&a.cable),
        cable_status: bytes(&a.cable_status),
        node_status: bytes(&a.node_status),
        pulley: a.pulley.as_deref().map(f32s).unwrap_or_default(),
    }
}

/// The in-plane upward normal of the chord, computed here independently of the crate.
pub fn normal(a: &Vector3<f64>, m: &Vector3<f64>, up: &Vector3<f64>) -> Vector3<f64> {
    let c = (m - a).normalize();
    let n = up - c * up.dot(&c);
    if n.norm() < 1e-12 {
        Vector3::zeros()
    } else {
        n.normalize()
    }
}

impl Decoded {
    /// Platform point of cable i at node j (m cables).
    pub fn end(&self, m: usize, j: usize, i: usize) -> Vector3<f64> {
        let e = 3 * (j * m + i);
        Vector3::new(self.end[e], self.end[e + 1], self.end[e + 2])
    }

    /// Interior point k (1..K−1) of cable i at node j as the page draws it at exaggeration
    /// s: `start + (M − start) t + s δ n̂` (`start`: the anchor, or the tangent point).
    #[allow(clippy::too_many_arguments)]
    pub fn point(
        &self,
        m: usize,
        k_pts: usize,
        j: usize,
        i: usize,
        k: usize,
        start: &Vector3<f64>,
        up: &Vector3<f64>,
        s: f64,
    ) -> Vector3<f64> {
        let end = self.end(m, j, i);
        let at = 2 * ((k_pts - 2) * (j * m + i) + (k - 1));
        let (t, delta) = (self.curve[at], self.curve[at + 1]);
        start + (end - start) * t + normal(start, &end, up) * (s * delta)
    }

    /// The 7 cable numbers of cable i at node j.
    pub fn values(&self, m: usize, j: usize, i: usize) -> &[f64] {
        &self.cable[7 * (j * m + i)..7 * (j * m + i) + 7]
    }

    /// The 5 pulley numbers (swivel, φ, span length) of cable i at node j.
    pub fn pulley(&self, m: usize, j: usize, i: usize) -> &[f64] {
        &self.pulley[5 * (j * m + i)..5 * (j * m + i) + 5]
    }
}

/// A node's IK: status, platform-end tensions, unstrained lengths.
pub type IkNode = (IkStatus, Vec<f64>, Vec<f64>);

/// The scene of `poses` drawn with `model` (`k_pts` points per curve) with the tensions of
/// the decoupled IK with `model` (QPA about `reference`), and the IK of each node.
pub fn ik_scene(
    robot: &Robot,
    poses: &[[f64; 6]],
    model: CableModel,
    reference: TensionReference,
    k_pts: usize,
) -> (Scene, Vec<IkNode>) {
    let mut ik = Pipeline::new(robot, ik_settings(model, reference));
    let settings = SceneSettings {
        curve_points: k_pts,
    };
    let mut b = SceneBuilder::new(robot, model, settings).unwrap();
    let mut out = Vec::new();
    for p in poses {
        let r = ik.solve(robot, p);
        let t = ik.tension_solution().tensions_n.clone();
        b.push(&NodeInput {
            time_s: None,
            pose: *p,
            tensions_n: &t,
            status: r.status,
            message: r.message.as_deref(),
        });
        let lengths = ik.cable_solutions().iter().map(|c| c.length_m).collect();
        out.push((r.status, t, lengths));
    }
    (b.finish(SceneLabels::default()), out)
}

/// Decoupled IK with `model`, QPA tensions about `reference`.
pub fn ik_settings(model: CableModel, reference: TensionReference) -> PipelineSettings {
    PipelineSettings {
        cable: model,
        tension: TensionSettings {
            reference,
            ..TensionSettings::default()
        },
        ..PipelineSettings::default()
    }
}
