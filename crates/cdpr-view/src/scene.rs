//! The data of a view: the robot, and per node the platform pose and every cable's computed
//! curve and numbers, held as flat `f32` arrays (see the crate docs for the layout).
//!
//! [`SceneBuilder::push`] takes one node (pose + platform-end tensions), solves each cable
//! for its tension with the chosen [`CableModel`] ([`CableSolver::solve_tension`]), samples
//! the curve ([`CableSolver::sample_curve`], equally spaced in unstrained arc length) and
//! stores each interior point `p` as its chord coordinates `(t, δ)`:
//!
//! ```text
//! c = M − a,  n̂ = (ẑ − (ẑ·ĉ)ĉ)/|…|  (in the vertical cable plane, ⊥ chord, upwards; 0 if vertical)
//! t = (p − a)·c / |c|²,  δ = (p − a)·n̂,   p = a + t c + δ n̂  (exact: the curve lies in that plane)
//! ```
//!
//! and the page draws `p(s) = a + t c + s δ n̂` for the sag exaggeration `s` (1×…1000×):
//! the deviation from the chord scaled by `s` ([`exaggerated`]).
//!
//! A cable over a guide pulley is solved over it ([`crate::pulley`]), and its free span is
//! stored the same way with the tangent point `C` in place of `a`.

use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use cdpr::cable::cable_solvers;
use cdpr::cable::pulley::{solve_tension_at, PulleyCable};
use cdpr::cable::{CableModel, CablePlane, CableSolution, CableSolver, CableStatus};
use cdpr::pipeline::IkStatus;
use cdpr::{Pose, Robot, StraightIk};

use crate::encode::{base64, base64_f32};
use crate::pulley::{solved_fields, straight_fields, PulleyMeta};
use crate::ViewError;

/// Numbers stored per cable and node, in this order (the `cable` array, [`SceneMeta::arrays`]).
pub const CABLE_FIELDS: [&str; 7] = [
    "length_m",
    "sag_correction_m",
    "max_deflection_m",
    "tension_n",
    "tension_anchor_n",
    "H_n",
    "V_n",
];

/// The cable-status code of a cable that was not solved (no tension, or no cable plane).
pub const NOT_SOLVED: u8 = 255;

/// Settings of a view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SceneSettings {
    /// Points per cable curve, both ends included (3..=257). Default 17: 16 segments draw a
    /// catenary smoothly even at 1000× sag, and 10,000 nodes of an 8-cable robot stay at
    /// ~12 MB of curve data.
    pub curve_points: usize,
}

impl Default for SceneSettings {
    fn default() -> Self {
        SceneSettings { curve_points: 17 }
    }
}

/// What the page says the data is (shown in its info panel).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SceneLabels {
    /// Page title (e.g. `tho8 — circle`).
    pub title: String,
    /// Tension method that produced the tensions (`qpa`, …; empty if unknown).
    pub tension_method: String,
    /// `decoupled` or `coupled` (empty if unknown).
    pub coupling: String,
    /// Where the nodes come from (`--pose …`, a file name, `--path circle`).
    pub source: String,
}

/// One node to draw.
#[derive(Debug, Clone, Copy)]
pub struct NodeInput<'a> {
    /// Time of the node, s (`None`: untimed; the page then steps by node).
    pub time_s: Option<f64>,
    /// Platform pose `[x, y, z, rx, ry, rz]` (m, rad).
    pub pose: [f64; 6],
    /// Tension at the platform end of each cable, N (NaN: none; that cable is drawn as its
    /// chord, in the "not solved" colour).
    pub tensions_n: &'a [f64],
    /// The node's status from the pipeline that produced the tensions.
    pub status: IkStatus,
    /// Why the node is not `ok`.
    pub message: Option<&'a str>,
}

/// One cable of the robot, as the page draws it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CableMeta {
    /// `a_i` in B, m.
    pub anchor_m: [f64; 3],
    /// `b_i` in E, m.
    pub attachment_m: [f64; 3],
    /// Lower tension bound, N.
    pub tension_min_n: f64,
    /// Upper tension bound, N.
    pub tension_max_n: f64,
    /// Weight per unstrained metre in the drawn model, N/m (0 for massless models): the
    /// page's tension along the cable is `√(H² + (V − w (L0 − s))²)` at arc coordinate `s`.
    pub weight_per_m_n: f64,
    /// Guide pulley (SPEC §7.3; `anchor_m` is then its entry point), `null` without one:
    /// with the per-node array `pulley` ([`crate::pulley`]) the page draws the pulley, the
    /// wrapped arc and the free span from the tangent point `C`.
    pub pulley: Option<PulleyMeta>,
}

/// The scene description the page reads (`<script id="cdpr-scene" type="application/json">`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneMeta {
    /// Data format name and version: `cdpr-view/1`.
    pub format: &'static str,
    /// What the data is.
    pub labels: SceneLabels,
    /// Robot name.
    pub robot: String,
    /// Motion pattern (`3R3T`, …).
    pub motion: String,
    /// Cable model of the curves (`catenary`, …).
    pub cable_model: &'static str,
    /// Unit vertical `ẑ = −g/|g|`.
    pub up: [f64; 3],
    /// Frame box (the anchors' bounding box, down to the floor `z = 0`), lower corner, m.
    pub frame_min_m: [f64; 3],
    /// Frame box, upper corner, m.
    pub frame_max_m: [f64; 3],
    /// Platform box in E (the attachments' bounding box, at least 3 % of the frame size in
    /// each direction), lower corner, m.
    pub platform_min_m: [f64; 3],
    /// Platform box in E, upper corner, m.
    pub platform_max_m: [f64; 3],
    /// The cables.
    pub cables: Vec<CableMeta>,
    /// Number of nodes.
    pub nodes: usize,
    /// Points per curve (both ends included).
    pub curve_points: usize,
    /// Names of the per-cable numbers ([`CABLE_FIELDS`]).
    pub cable_fields: [&'static str; 7],
    /// Names of the cable status codes (index = code; 255 = not solved).
    pub cable_status_names: [&'static str; 7],
    /// Names of the node status codes.
    pub node_status_names: [&'static str; 3],
    /// `[node, message]` of the first 1000 nodes that are not `ok`.
    pub messages: Vec<(usize, String)>,
    /// Base64 arrays (little-endian): `time_s` (n f32, absent if untimed), `pose` (n × 6
    /// f32), `end_m` (n × m × 3 f32, platform points `M_i`), `curve` (n × m × (K − 2) × 2
    /// f32, interior points as `(t, δ)`), `cable` (n × m × 7 f32, [`CABLE_FIELDS`]),
    /// `cable_status` (n × m u8), `node_status` (n u8); with pulleys also `pulley` (n × m ×
    /// 5 f32, [`crate::PULLEY_FIELDS`]).
    pub arrays: Arrays,
}

/// The base64 arrays of [`SceneMeta::arrays`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Arrays {
    /// Node times, s; absent for untimed nodes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_s: Option<String>,
    /// Poses.
    pub pose: String,
    /// Platform points.
    pub end_m: String,
    /// Curve interior points `(t, δ)`.
    pub curve: String,
    /// Per-cable numbers.
    pub cable: String,
    /// Cable status codes.
    pub cable_status: String,
    /// Node status codes.
    pub node_status: String,
    /// Per cable over a pulley: swivel, tangent angle, span length ([`crate::PULLEY_FIELDS`]);
    /// absent for a robot without pulleys.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pulley: Option<String>,
}

/// Largest deflection seen, and the counts the command reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneSummary {
    /// Nodes.
    pub nodes: usize,
    /// Nodes whose status is not `ok`.
    pub failed_nodes: usize,
    /// Cable curves that could not be computed (drawn as chords).
    pub unsolved_cables: usize,
    /// Largest `max_deflection_m`, m.
    pub max_deflection_m: f64,
    /// Its cable.
    pub max_deflection_cable: usize,
    /// Its node.
    pub max_deflection_node: usize,
}

/// A finished scene: its description and its data.
#[derive(Debug, Clone)]
pub struct Scene {
    meta: SceneMeta,
    time_s: Option<Vec<f32>>,
    pose: Vec<f32>,
    end_m: Vec<f32>,
    curve: Vec<f32>,
    cable: Vec<f32>,
    cable_status: Vec<u8>,
    node_status: Vec<u8>,
    /// [`crate::PULLEY_FIELDS`] per node and cable (robots with pulleys only).
    pulley: Option<Vec<f32>>,
    summary: SceneSummary,
}

/// Collects nodes into a [`Scene`].
pub struct SceneBuilder<'r> {
    robot: &'r Robot,
    solvers: Vec<CableSolver>,
    ik: StraightIk,
    up: Vector3<f64>,
    k: usize,
    samples: Vec<Vector2<f64>>,
    scene: Scene,
}

/// `a + t c + s δ n̂`: the drawn point of chord coordinates `(t, δ)` at sag exaggeration `s`
/// (`c = M − a`; `n̂` from [`chord_normal`]).
pub fn exaggerated(
    anchor: &Vector3<f64>,
    end: &Vector3<f64>,
    up: &Vector3<f64>,
    t: f64,
    delta: f64,
    s: f64,
) -> Vector3<f64> {
    anchor + (end - anchor) * t + chord_normal(anchor, end, up) * (s * delta)
}

/// The unit normal of the chord `a → M` in the vertical plane through it, pointing up:
/// `(ẑ − (ẑ·ĉ)ĉ)/|…|`; zero for a vertical (or zero) chord.
pub fn chord_normal(anchor: &Vector3<f64>, end: &Vector3<f64>, up: &Vector3<f64>) -> Vector3<f64> {
    let c = end - anchor;
    let len = c.norm();
    if len == 0.0 {
        return Vector3::zeros();
    }
    let ch = c / len;
    let n = up - ch * up.dot(&ch);
    let nn = n.norm();
    if nn < 1e-12 {
        Vector3::zeros()
    } else {
        n / nn
    }
}

impl<'r> SceneBuilder<'r> {
    /// A builder drawing `robot`'s cables with `model`.
    pub fn new(
        robot: &'r Robot,
        model: CableModel,
        settings: SceneSettings,
    ) -> Result<SceneBuilder<'r>, ViewError> {
        let k = settings.curve_points;
        if !(3..=257).contains(&k) {
            return Err(ViewError::CurvePoints { got: k });
        }
        let up = CablePlane::up(robot.gravity_m_s2()).ok_or(ViewError::Gravity)?;
        let solvers = cable_solvers(robot, model);
        let meta = meta(robot, model, &solvers, up, k);
        Ok(SceneBuilder {
            robot,
            solvers,
            ik: StraightIk::new(robot),
            up,
            k,
            samples: vec![Vector2::zeros(); k],
            scene: Scene {
                meta,
                time_s: Some(Vec::new()),
                pose: Vec::new(),
                end_m: Vec::new(),
                curve: Vec::new(),
                cable: Vec::new(),
                cable_status: Vec::new(),
                node_status: Vec::new(),
                pulley: robot.has_pulleys().then(Vec::new),
                summary: SceneSummary::default(),
            },
        })
    }

    /// Adds one node. Problems become the node's status (an invalid pose, a wrong number
    /// of tensions) or the cable's (no curve for that tension): nothing is dropped.
    pub fn push(&mut self, node: &NodeInput) {
        let m = self.robot.cable_count();
        let s = &mut self.scene;
        match (&mut s.time_s, node.time_s) {
            (Some(v), Some(t)) => v.push(t as f32),
            (times, _) => *times = None,
        }
        s.pose.extend(node.pose.iter().map(|&x| x as f32));
        let mut status = node.status;
        let mut message = node.message.map(String::from);
        let pose = Pose::from_slice(&node.pose)
            .and_then(|p| p.check_for(self.robot).map(|_| p))
            .and_then(|p| self.ik.compute(self.robot, &p));
        let placed = pose.is_ok();
        // An error node keeps the pipeline's own message (e.g. the input row's problem).
        let check = node.status != IkStatus::Error;
        match &pose {
            Err(e) if check => {
                status = IkStatus::Error;
                message = Some(format!("pose: {e}"));
            }
            Ok(()) if check && node.tensions_n.len() != m => {
                status = IkStatus::Error;
                message = Some(format!(
                    "expected {m} tensions (one per cable), got {}",
                    node.tensions_n.len()
                ));
            }
            _ => {}
        }
        let node_index = s.node_status.len();
        for i in 0..m {
            let end = if placed {
                self.ik.platform_point_m[i]
            } else {
                Vector3::from_element(f64::NAN)
            };
            let tension = match node.tensions_n.get(i) {
                Some(&t) if status != IkStatus::Error => t,
                _ => f64::NAN,
            };
            self.cable(i, node_index, &end, tension);
        }
        let s = &mut self.scene;
        s.node_status.push(node_status_code(status));
        if status != IkStatus::Ok {
            s.summary.failed_nodes += 1;
            if s.meta.messages.len() < 1000 {
                let text = message.unwrap_or_else(|| status.name().to_string());
                s.meta.messages.push((node_index, text));
            }
        }
        s.summary.nodes += 1;
    }

    /// Solves and stores cable `i` of node `node` ending at `end` with platform-end tension
    /// `tension` (NaN: not solved).
    fn cable(&mut self, i: usize, node: usize, end: &Vector3<f64>, tension: f64) {
        let d = if self.robot.cables()[i].pulley.is_some() {
            self.over_pulley(i, end, tension)
        } else {
            self.without_pulley(i, end, tension)
        };
        let (c, n) = (end - d.start, chord_normal(&d.start, end, &self.up));
        let s = &mut self.scene;
        s.end_m.extend(end.iter().map(|&x| x as f32));
        for k in 1..self.k - 1 {
            let (t, delta) = match &d.plane {
                Some(plane) => {
                    let rel = plane.to_base(&self.samples[k]) - d.start;
                    (rel.dot(&c) / c.norm_squared(), rel.dot(&n))
                }
                None => (k as f64 / (self.k - 1) as f64, 0.0),
            };
            s.curve.push(t as f32);
            s.curve.push(delta as f32);
        }
        s.cable.extend(d.values.iter().map(|&x| x as f32));
        s.cable_status.push(d.status);
        if let Some(p) = &mut s.pulley {
            p.extend(d.pulley.iter().map(|&x| x as f32));
        }
        if d.plane.is_none() {
            s.summary.unsolved_cables += 1;
        } else if d.values[2] > s.summary.max_deflection_m {
            s.summary.max_deflection_m = d.values[2];
            s.summary.max_deflection_cable = i;
            s.summary.max_deflection_node = node;
        }
    }

    /// Cable `i` from its anchor (no pulley).
    fn without_pulley(&mut self, i: usize, end: &Vector3<f64>, tension: f64) -> Drawn {
        let anchor = self.robot.cables()[i].anchor_m;
        let plane = if tension.is_finite() {
            CablePlane::with_up(&anchor, end, &self.up)
        } else {
            None
        };
        let sol = plane.map(|p| self.solvers[i].solve_tension(p.x_m, p.z_m, tension));
        // The plane of a curve that can be drawn (solved, finite samples in `self.samples`).
        let drawn = match (plane, &sol) {
            (Some(plane), Some(sol)) if sample(&self.solvers[i], sol, &mut self.samples) => {
                Some(plane)
            }
            _ => None,
        };
        Drawn {
            start: anchor,
            // Numbers only for a drawn curve (a failed solve's last iterate means nothing).
            values: match (&sol, &drawn) {
                (Some(sol), Some(_)) => cable_values(sol),
                _ => [f64::NAN; 7],
            },
            plane: drawn,
            status: sol.map_or(NOT_SOLVED, |sol| cable_status_code(sol.status)),
            pulley: [f64::NAN; 5],
        }
    }

    /// Cable `i` over its pulley: the library's solution over the pulley for `tension`
    /// (its free span's plane starts at the tangent point `C`); not drawn, the straight
    /// pulley geometry's chord from its `C`.
    fn over_pulley(&mut self, i: usize, end: &Vector3<f64>, tension: f64) -> Drawn {
        let spec = &self.robot.cables()[i];
        // The straight IK's geometry is this node's only if the node has platform points.
        let geometry = self.ik.pulley_geometry[i].filter(|_| end.iter().all(|x| x.is_finite()));
        let (Some(pulley), Some(g)) = (&spec.pulley, geometry) else {
            return Drawn::chord(spec.anchor_m, [f64::NAN; 5]);
        };
        let straight = Drawn::chord(g.tangent_point_m, straight_fields(&g));
        if !tension.is_finite() {
            return straight;
        }
        let cable = PulleyCable {
            solver: &self.solvers[i],
            pulley,
            entry_m: spec.anchor_m,
            up: self.up,
        };
        let sol = solve_tension_at(&cable, end, &g, tension, None);
        let status = cable_status_code(sol.status);
        if sample(&self.solvers[i], &sol.span, &mut self.samples) {
            Drawn {
                start: sol.plane.anchor_m,
                plane: Some(sol.plane),
                status,
                values: cable_values(&sol.cable()),
                pulley: solved_fields(&sol),
            }
        } else {
            Drawn { status, ..straight }
        }
    }

    /// The scene, with `labels`.
    pub fn finish(mut self, labels: SceneLabels) -> Scene {
        let s = &mut self.scene;
        s.meta.labels = labels;
        s.meta.nodes = s.node_status.len();
        if s.meta.nodes == 0 {
            s.time_s = None;
        }
        s.meta.arrays = Arrays {
            time_s: s.time_s.as_deref().map(base64_f32),
            pose: base64_f32(&s.pose),
            end_m: base64_f32(&s.end_m),
            curve: base64_f32(&s.curve),
            cable: base64_f32(&s.cable),
            cable_status: base64(&s.cable_status),
            node_status: base64(&s.node_status),
            pulley: s.pulley.as_deref().map(base64_f32),
        };
        self.scene
    }
}

/// One cable of a node, solved for drawing.
struct Drawn {
    /// Where the drawn chord starts: the anchor, or the tangent point `C` on its pulley.
    start: Vector3<f64>,
    /// The plane of the drawn curve (origin at `start`; its samples in the builder's
    /// `samples`); `None`: drawn as the chord.
    plane: Option<CablePlane>,
    /// Cable status code.
    status: u8,
    /// [`CABLE_FIELDS`] (NaN unless drawn).
    values: [f64; 7],
    /// [`crate::PULLEY_FIELDS`] (NaN without pulley).
    pulley: [f64; 5],
}

impl Drawn {
    /// A cable not solved, drawn as its chord from `start`.
    fn chord(start: Vector3<f64>, pulley: [f64; 5]) -> Drawn {
        Drawn {
            start,
            plane: None,
            status: NOT_SOLVED,
            values: [f64::NAN; 7],
            pulley,
        }
    }
}

/// Samples the curve of a solved cable into `out`; `false` if the solution cannot be drawn
/// (neither converged nor slack, or a non-finite point).
fn sample(solver: &CableSolver, sol: &CableSolution, out: &mut [Vector2<f64>]) -> bool {
    if !matches!(sol.status, CableStatus::Converged | CableStatus::Slack) {
        return false;
    }
    solver.sample_curve(sol.h_n, sol.v_n, sol.length_m, out);
    out.iter().all(|p| p.x.is_finite() && p.y.is_finite())
}

/// The [`CABLE_FIELDS`] of a solution.
fn cable_values(sol: &CableSolution) -> [f64; 7] {
    [
        sol.length_m,
        sol.sag_correction_m,
        sol.max_deflection_m,
        sol.tension_n,
        sol.tension_anchor_n,
        sol.h_n,
        sol.v_n,
    ]
}

fn meta(
    robot: &Robot,
    model: CableModel,
    solvers: &[CableSolver],
    up: Vector3<f64>,
    k: usize,
) -> SceneMeta {
    let (mut lo, mut hi) = bounds(robot.cables().iter().map(|c| c.anchor_m));
    lo.z = lo.z.min(0.0);
    hi.z = hi.z.max(0.0);
    let size = (hi - lo).norm().max(1e-3);
    let (mut plo, mut phi) = bounds(robot.cables().iter().map(|c| c.attachment_m));
    for d in 0..3 {
        let min = 0.03 * size;
        if phi[d] - plo[d] < min {
            let mid = 0.5 * (phi[d] + plo[d]);
            plo[d] = mid - 0.5 * min;
            phi[d] = mid + 0.5 * min;
        }
    }
    let arr = |v: Vector3<f64>| [v.x, v.y, v.z];
    SceneMeta {
        format: "cdpr-view/1",
        labels: SceneLabels::default(),
        robot: robot.name().to_string(),
        motion: robot.motion().name().to_string(),
        cable_model: model.name(),
        up: arr(up),
        frame_min_m: arr(lo),
        frame_max_m: arr(hi),
        platform_min_m: arr(plo),
        platform_max_m: arr(phi),
        cables: robot
            .cables()
            .iter()
            .zip(solvers)
            .map(|(c, s)| CableMeta {
                anchor_m: arr(c.anchor_m),
                attachment_m: arr(c.attachment_m),
                tension_min_n: c.props.tension_min_n,
                tension_max_n: c.props.tension_max_n,
                weight_per_m_n: s.model.effective(&s.params).0,
                pulley: c.pulley.as_ref().map(PulleyMeta::from),
            })
            .collect(),
        nodes: 0,
        curve_points: k,
        cable_fields: CABLE_FIELDS,
        cable_status_names: CABLE_STATUSES.map(CableStatus::name),
        node_status_names: NODE_STATUSES.map(IkStatus::name),
        messages: Vec::new(),
        arrays: Arrays {
            time_s: None,
            pose: String::new(),
            end_m: String::new(),
            curve: String::new(),
            cable: String::new(),
            cable_status: String::new(),
            node_status: String::new(),
            pulley: None,
        },
    }
}

/// The cable statuses in code order (code = index; [`NOT_SOLVED`] = not solved).
const CABLE_STATUSES: [CableStatus; 7] = [
    CableStatus::Converged,
    CableStatus::Infeasible,
    CableStatus::Slack,
    CableStatus::Indeterminate,
    CableStatus::InvalidInput,
    CableStatus::MaxIterations,
    CableStatus::NotProgressing,
];

/// The node statuses in code order.
const NODE_STATUSES: [IkStatus; 3] = [IkStatus::Ok, IkStatus::Infeasible, IkStatus::Error];

fn cable_status_code(status: CableStatus) -> u8 {
    CABLE_STATUSES
        .iter()
        .position(|s| *s == status)
        .map_or(NOT_SOLVED, |k| k as u8)
}

fn node_status_code(status: IkStatus) -> u8 {
    NODE_STATUSES
        .iter()
        .position(|s| *s == status)
        .unwrap_or(NODE_STATUSES.len() - 1) as u8
}

fn bounds(points: impl Iterator<Item = Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::from_element(f64::INFINITY);
    let mut hi = Vector3::from_element(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    (lo, hi)
}

impl Scene {
    /// The description (what the page reads), with the arrays in base64.
    pub fn meta(&self) -> &SceneMeta {
        &self.meta
    }

    /// Counts and the largest deflection.
    pub fn summary(&self) -> SceneSummary {
        self.summary
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.meta.nodes
    }

    /// The description as JSON, safe inside a `<script>` element (`<` written `\u003c`).
    pub fn to_json(&self) -> String {
        serde_json::to_string(&self.meta)
            .unwrap_or_default()
            .replace('<', "\\u003c")
    }
}
