//! The closed-loop dynamic plant (see the module docs of [`super`] for the scheme).

use nalgebra::{Vector3, Vector6};

use super::{
    empty_report, pose_error, Command, NodeStatus, SimulationNode, SimulationReport,
    SimulationSettings,
};
use crate::cable::cable_solvers;
use crate::cable::pulley::{self, PulleySolution};
use crate::cable::{CableEndForces, CableModel, CablePlane, CableSolver, CableState, CableStatus};
use crate::control::{WinchReference, WinchState};
use crate::dynamics::{PlatformState, RigidBody};
use crate::kinematics::FkStatus;
use crate::pipeline::{IkStatus, Pipeline};
use crate::sag::sagging_fk;
use crate::statics::{external_wrench, Load};
use crate::trajectory::{TimedPath, Trajectory};
use crate::{Pose, Robot};

/// Quasi-static elastic-catenary cables acting on the platform: for given unstrained lengths
/// and a platform state, each cable's `(H, V)` from its length and end point, warm-started
/// from the previous evaluation ([`CableSolver::solve_length_forces`]: one or two Newton
/// steps per cable and evaluation; over a guide pulley its whole length over the pulley,
/// [`pulley::solve_cable_length`]).
struct CablePlant {
    solvers: Vec<CableSolver>,
    /// Unit vertical `ẑ` (`None` for a gravity that is not finite: no cable solves).
    up: Option<Vector3<f64>>,
    warm: Vec<Option<CableState>>,
    /// The last solve of each cable without a pulley, for the next one's guess.
    previous: Vec<Option<CableEndForces>>,
    pulley_warm: Vec<Option<PulleySolution>>,
    tension_n: Vec<f64>,
    tension_anchor_n: Vec<f64>,
}

impl CablePlant {
    fn new(robot: &Robot) -> CablePlant {
        let m = robot.cable_count();
        CablePlant {
            solvers: cable_solvers(robot, CableModel::ElasticCatenary),
            up: CablePlane::up(robot.gravity_m_s2()),
            warm: vec![None; m],
            previous: vec![None; m],
            pulley_warm: vec![None; m],
            tension_n: vec![0.0; m],
            tension_anchor_n: vec![0.0; m],
        }
    }

    /// Cable `i` of unstrained length `l0` reaching `point`: its pull on the platform (B),
    /// its tensions left in `tension_n`/`tension_anchor_n`. `None` if it has no solution.
    fn cable_force(
        &mut self,
        robot: &Robot,
        i: usize,
        point: &Vector3<f64>,
        l0: f64,
    ) -> Option<Vector3<f64>> {
        let c = &robot.cables()[i];
        // `(H, V)` and the two end tensions of a converged cable.
        let (status, plane, forces) = if c.pulley.is_some() {
            let (sol, plane, over) = pulley::solve_cable_length(
                c,
                &self.solvers[i],
                point,
                l0,
                robot.gravity_m_s2(),
                self.warm[i].as_ref(),
                self.pulley_warm[i].as_ref(),
            )?;
            if let Some(s) = over.filter(|s| s.status.is_converged()) {
                self.pulley_warm[i] = Some(s);
            }
            let forces = [sol.h_n, sol.v_n, sol.tension_n, sol.tension_anchor_n];
            (sol.status, plane, forces)
        } else {
            let plane = CablePlane::with_up(&c.anchor_m, point, self.up.as_ref()?)?;
            let (x, z) = (plane.x_m, plane.z_m);
            let guess = match &self.previous[i] {
                Some(p) => Some(p.predict(x, z, l0)),
                None => self.warm[i],
            };
            match self.solvers[i].solve_length_forces(x, z, l0, guess.as_ref()) {
                Ok(f) => {
                    self.previous[i] = Some(f);
                    let forces = [f.h_n, f.v_n, f.tension_n, f.tension_anchor_n];
                    (CableStatus::Converged, plane, forces)
                }
                Err(status) => (status, plane, [0.0; 4]),
            }
        };
        match status {
            CableStatus::Converged => {
                let [h, v, tension, tension_anchor] = forces;
                self.warm[i] = Some(CableState {
                    h_n: h,
                    v_n: v,
                    length_m: l0,
                });
                self.tension_n[i] = tension;
                self.tension_anchor_n[i] = tension_anchor;
                Some(plane.force_on_platform(h, v))
            }
            CableStatus::Slack => {
                self.tension_n[i] = 0.0;
                self.tension_anchor_n[i] = 0.0;
                Some(Vector3::zeros())
            }
            _ => None,
        }
    }

    /// Total wrench (cables + external) at `O_p` in B; the tensions are left in
    /// `tension_n`/`tension_anchor_n`. `None` if a cable has no solution.
    fn wrench(
        &mut self,
        robot: &Robot,
        load: &Load,
        state: &PlatformState,
        lengths_m: &[f64],
    ) -> Option<Vector6<f64>> {
        let rot = state.rotation();
        let mut total = external_wrench(robot, &rot, load);
        for (i, c) in robot.cables().iter().enumerate() {
            let rb = rot * c.attachment_m;
            let point = state.position_m + rb;
            // `lengths_m` are winch commands: the true unstrained length adds the cable's
            // zero offset (SPEC §7.6), as `sagging_fk` does for the quasi-static plant.
            let f = self.cable_force(robot, i, &point, lengths_m[i] + c.length_offset_m)?;
            let mom = rb.cross(&f);
            for k in 0..3 {
                total[k] += f[k];
                total[k + 3] += mom[k];
            }
        }
        Some(total)
    }
}

/// Commands planned on the time grid (flat, `m` values per grid point).
struct Plan {
    length_m: Vec<f64>,
    tension_n: Vec<f64>,
    tension_anchor_n: Vec<f64>,
    message: Vec<Option<String>>,
}

fn plan(
    robot: &Robot,
    path: &TimedPath,
    settings: &SimulationSettings,
    body: &RigidBody,
    points: usize,
) -> Plan {
    let m = robot.cable_count();
    let mut pipeline = Pipeline::new(
        robot,
        settings.compensation.pipeline_settings(
            settings.tension.clone(),
            settings.load,
            settings.surrogate.clone(),
        ),
    );
    let mut report = pipeline.empty_report();
    let mut p = Plan {
        length_m: Vec::with_capacity(points * m),
        tension_n: Vec::with_capacity(points * m),
        tension_anchor_n: Vec::with_capacity(points * m),
        message: Vec::with_capacity(points),
    };
    for j in 0..points {
        let s = path.evaluate(j as f64 * settings.step_s);
        let rate = body.momentum_rate(&s.pose.rotation(), &s.velocity, &s.acceleration);
        pipeline.solve_with_momentum(robot, &s.pose, &rate, &mut report);
        let c = Command::from_report(&report, m);
        let usable = c.length_m.iter().all(|l| l.is_finite() && *l > 0.0)
            && c.tension_anchor_n.iter().all(|t| t.is_finite());
        let message = (c.status != IkStatus::Ok)
            .then(|| c.message.clone().unwrap_or_else(|| "command failed".into()));
        if usable {
            p.length_m.extend(&c.length_m);
            p.tension_n.extend(&c.tension_n);
            p.tension_anchor_n.extend(&c.tension_anchor_n);
        } else if j > 0 {
            // Hold the previous command (the node is reported as failed).
            for buf in [&mut p.length_m, &mut p.tension_n, &mut p.tension_anchor_n] {
                let start = buf.len() - m;
                buf.extend_from_within(start..);
            }
        } else {
            return p;
        }
        p.message.push(message.or_else(|| {
            (!usable).then(|| "command model gave no lengths (holding the last)".into())
        }));
    }
    p
}

fn failed_nodes(
    nodes: &Trajectory,
    from: usize,
    status: NodeStatus,
    message: &str,
    m: usize,
    out: &mut Vec<SimulationNode>,
) {
    for (k, s) in nodes.samples.iter().enumerate().skip(from) {
        out.push(SimulationNode {
            node: k,
            time_s: s.time_s,
            status,
            message: Some(message.to_string()),
            desired: s.pose.to_array(),
            actual: [f64::NAN; 6],
            position_error_m: f64::NAN,
            orientation_error_rad: f64::NAN,
            commanded_length_m: vec![f64::NAN; m],
            actual_length_m: vec![f64::NAN; m],
            planned_tension_n: vec![f64::NAN; m],
            tension_n: vec![f64::NAN; m],
        });
    }
}

fn lerp(a: &[f64], b: &[f64], f: f64) -> Vec<f64> {
    let mut out = a.to_vec();
    lerp_into(&mut out, a, b, f);
    out
}

/// `out = a + f (b − a)`, element by element.
fn lerp_into(out: &mut [f64], a: &[f64], b: &[f64], f: f64) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + f * (y - x);
    }
}

pub(super) fn run(
    robot: &Robot,
    path: &TimedPath,
    nodes: &Trajectory,
    settings: &SimulationSettings,
    steps: usize,
) -> SimulationReport {
    let m = robot.cable_count();
    let dt = settings.step_s;
    let load = &settings.load;
    let body = RigidBody::for_robot(robot, load);
    let winch = robot.winch();
    let mut out = Vec::with_capacity(nodes.samples.len());
    // Grid points 0..=steps plus one beyond for the reference differences.
    let plan = plan(robot, path, settings, &body, steps + 2);
    if plan.message.len() < steps + 2 {
        let msg = plan.message.first().cloned().flatten();
        let msg = msg.unwrap_or_else(|| "no command at the start".into());
        failed_nodes(nodes, 0, NodeStatus::CommandFailed, &msg, m, &mut out);
        return empty_report(settings, out);
    }
    let cmd = |j: usize| &plan.length_m[j * m..(j + 1) * m];
    let home = cmd(0).to_vec();
    let Some(desired0) = nodes.samples.first().map(|s| s.pose) else {
        return empty_report(settings, out);
    };
    // Start at rest in the plant's equilibrium under the first commands.
    let start = match sagging_fk(
        robot,
        CableModel::ElasticCatenary,
        &home,
        load,
        Some(&desired0),
        &settings.fk,
    ) {
        Ok(fk) if fk.status == FkStatus::Converged => fk,
        Ok(fk) => {
            let msg = format!("no initial equilibrium: {}", fk.status.name());
            failed_nodes(nodes, 0, NodeStatus::PlantFailed, &msg, m, &mut out);
            return empty_report(settings, out);
        }
        Err(e) => {
            let msg = format!("no initial equilibrium: {e}");
            failed_nodes(nodes, 0, NodeStatus::PlantFailed, &msg, m, &mut out);
            return empty_report(settings, out);
        }
    };
    let mut plant = CablePlant::new(robot);
    plant.warm = start.cables.iter().map(|c| Some(c.state())).collect();
    let mut state = PlatformState::at_rest(&start.pose);
    let mut winches = vec![WinchState::at_rest(0.0); m];
    // The wrench at the start of each step (the first RK4 stage): the last evaluation of the
    // step before, at the same state and lengths.
    let Some(mut wrench_now) = plant.wrench(robot, load, &state, &home) else {
        let msg = "plant cables have no solution at the start";
        failed_nodes(nodes, 0, NodeStatus::PlantFailed, msg, m, &mut out);
        return empty_report(settings, out);
    };
    let mut tension = plant.tension_n.clone();
    let mut paid = home.clone();
    // Per-step buffers: the winch positions and tensions at the step's start, the lengths
    // of an RK4 stage.
    let (mut before, mut tension_before, mut lengths) =
        (home.clone(), tension.clone(), home.clone());
    let k_ref = winch.gear_ratio / winch.drum_radius_m;
    let mut next = 0;
    let status_between = |j: usize| -> (NodeStatus, Option<String>) {
        match plan.message[j].as_ref().or(plan.message[j + 1].as_ref()) {
            Some(msg) => (NodeStatus::CommandFailed, Some(msg.clone())),
            None => (NodeStatus::Ok, None),
        }
    };
    let record = |k: usize,
                  j: usize,
                  f: f64,
                  a: (&PlatformState, &[f64], &[f64]),
                  b: (&PlatformState, &[f64], &[f64]),
                  out: &mut Vec<SimulationNode>| {
        let s = &nodes.samples[k];
        let position = a.0.position_m + (b.0.position_m - a.0.position_m) * f;
        let orientation = a.0.orientation.slerp(&b.0.orientation, f);
        let (rx, ry, rz) = orientation.to_rotation_matrix().euler_angles();
        let actual = Pose {
            position_m: position,
            angles_rad: Vector3::new(rx, ry, rz),
        };
        let (dp, dr) = pose_error(&s.pose, &actual);
        let (status, message) = status_between(j);
        let pt = |jj: usize| &plan.tension_n[jj * m..(jj + 1) * m];
        out.push(SimulationNode {
            node: k,
            time_s: s.time_s,
            status,
            message,
            desired: s.pose.to_array(),
            actual: actual.to_array(),
            position_error_m: dp,
            orientation_error_rad: dr,
            commanded_length_m: lerp(cmd(j), cmd(j + 1), f),
            actual_length_m: lerp(a.1, b.1, f),
            planned_tension_n: lerp(pt(j), pt(j + 1), f),
            tension_n: lerp(a.2, b.2, f),
        });
    };
    while next < nodes.samples.len() && nodes.samples[next].time_s <= 0.0 {
        let now = (&state, paid.as_slice(), tension.as_slice());
        record(next, 0, 0.0, now, now, &mut out);
        next += 1;
    }
    let mut done = 0;
    for j in 0..steps {
        let t = j as f64 * dt;
        let (jm, jp) = (j.saturating_sub(1), j + 1);
        before.copy_from_slice(&paid);
        tension_before.copy_from_slice(&tension);
        for (i, w) in winches.iter_mut().enumerate() {
            let (l_m, l_0, l_p) = (cmd(jm)[i], cmd(j)[i], cmd(jp)[i]);
            let reference = WinchReference {
                angle_rad: k_ref * (l_0 - home[i]),
                velocity_rad_s: k_ref * (l_p - l_m) / (dt * (jp - jm) as f64),
                acceleration_rad_s2: k_ref * (l_p - 2.0 * l_0 + l_m) / (dt * dt),
            };
            let ff = plan.tension_anchor_n[j * m + i];
            w.step(winch, &reference, ff, plant.tension_anchor_n[i], dt);
            paid[i] = home[i] + w.paid_out_m(winch);
        }
        let mut failed = false;
        let stepped =
            body.rk4_step_from(robot.motion(), &state, &wrench_now, t, dt, &mut |ts, s| {
                let f = ((ts - t) / dt).clamp(0.0, 1.0);
                lerp_into(&mut lengths, &before, &paid, f);
                plant.wrench(robot, load, s, &lengths).unwrap_or_else(|| {
                    failed = true;
                    Vector6::zeros()
                })
            });
        let new_state = match stepped {
            Some(s)
                if !failed
                    && s.position_m
                        .iter()
                        .chain(s.velocity.iter())
                        .all(|x| x.is_finite()) =>
            {
                s
            }
            _ => {
                let msg = format!("the integration failed at t = {t:.4} s (a cable has no solution or the state diverged)");
                failed_nodes(nodes, next, NodeStatus::PlantFailed, &msg, m, &mut out);
                next = nodes.samples.len();
                done = j;
                break;
            }
        };
        let Some(w) = plant.wrench(robot, load, &new_state, &paid) else {
            let msg = format!("a plant cable has no solution at t = {:.4} s", t + dt);
            failed_nodes(nodes, next, NodeStatus::PlantFailed, &msg, m, &mut out);
            next = nodes.samples.len();
            done = j + 1;
            break;
        };
        wrench_now = w;
        tension.copy_from_slice(&plant.tension_n);
        let t_next = t + dt;
        while next < nodes.samples.len() && nodes.samples[next].time_s <= t_next + 1e-12 * dt {
            let f = ((nodes.samples[next].time_s - t) / dt).clamp(0.0, 1.0);
            record(
                next,
                j,
                f,
                (&state, &before, &tension_before),
                (&new_state, &paid, &tension),
                &mut out,
            );
            next += 1;
        }
        state = new_state;
        done = j + 1;
    }
    // Nodes at exactly the end time that round-off left over.
    while next < nodes.samples.len() {
        let now = (&state, paid.as_slice(), tension.as_slice());
        record(next, steps, 0.0, now, now, &mut out);
        next += 1;
    }
    let mut report = empty_report(settings, out);
    report.steps = done;
    report
}
