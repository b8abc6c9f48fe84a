//! Guide pulleys in the view (SPEC §7.3): for each cable over a pulley the page's data give
//! the library's solution over the pulley — the tangent point `C` (rebuilt from the stored
//! swivel and tangent angle, as the page does) is the library's and lies on the pulley
//! circle, the drawn free span starts at `C`, leaves it along the circle's tangent and is
//! the library's span point for point, the wrap is the library's — on the example robots,
//! on random robots with vertical and tilted swivel axes, for every exact cable model; cables
//! without pulley on the same robot are drawn from their anchors as before.

mod common;

use nalgebra::Vector3;

use cdpr::cable::pulley::{solve_tension, PulleyCable, PulleySolution};
use cdpr::cable::{cable_solvers, CableModel, CablePlane};
use cdpr::kinematics::pulley::pulley_geometry;
use cdpr::pipeline::{IkStatus, Pipeline};
use cdpr::tension::TensionReference;
use cdpr::{Pose, Robot, StraightIk};
use cdpr_testkit::{
    feasible_poses, random_robot_spec, with_random_pulleys, PulleyAxes, Rng, RobotShape,
};
use cdpr_view::{
    circle_point, NodeInput, Scene, SceneBuilder, SceneLabels, SceneSettings, NOT_SOLVED,
};

use common::{decode, ik_scene, ik_settings, IkNode};

fn example(name: &str) -> Robot {
    let path = format!(
        "{}/../../examples/robots/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    cdpr::model::load_robot(&path).unwrap()
}

/// The scene of `poses` with the IK's tensions (QPA, mid reference), `k_pts` points per curve.
fn scene_of(
    robot: &Robot,
    poses: &[[f64; 6]],
    model: CableModel,
    k_pts: usize,
) -> (Scene, Vec<IkNode>) {
    ik_scene(robot, poses, model, TensionReference::Mid, k_pts)
}

/// The library's solution of cable i over its pulley to `end` at platform-end tension `tau`.
fn library(
    robot: &Robot,
    model: CableModel,
    i: usize,
    end: &Vector3<f64>,
    tau: f64,
) -> PulleySolution {
    let c = &robot.cables()[i];
    let solver = cable_solvers(robot, model)[i];
    let cable = PulleyCable {
        solver: &solver,
        pulley: c.pulley.as_ref().unwrap(),
        entry_m: c.anchor_m,
        up: CablePlane::up(robot.gravity_m_s2()).unwrap(),
    };
    solve_tension(&cable, end, tau, None)
}

/// What [`check`] saw: the largest errors, m (and rad for the tangent).
#[derive(Debug, Default)]
struct Worst {
    tangent_point_m: f64,
    curve_m: f64,
    wrap_m: f64,
    /// Largest |δ| of a span over a pulley (the spans do sag).
    delta_m: f64,
    pulley_cables: usize,
}

/// Checks every cable of every node of the scene against the library (module docs).
fn check(robot: &Robot, poses: &[[f64; 6]], model: CableModel, k_pts: usize) -> Worst {
    let (scene, ik) = scene_of(robot, poses, model, k_pts);
    let d = decode(&scene);
    let m = robot.cable_count();
    let up = CablePlane::up(robot.gravity_m_s2()).unwrap();
    let solver = cable_solvers(robot, model);
    let mut straight = StraightIk::new(robot);
    let mut worst = Worst::default();
    assert_eq!(d.pulley.len(), 5 * m * poses.len(), "a pulley array");
    for (j, p) in poses.iter().enumerate() {
        let (status, tau, lengths) = &ik[j];
        assert_eq!(*status, IkStatus::Ok, "{}: node {j}", robot.name());
        straight
            .compute(robot, &Pose::from_slice(p).unwrap())
            .unwrap();
        for (i, cable) in robot.cables().iter().enumerate() {
            let end = straight.platform_point_m[i];
            let a = cable.anchor_m;
            let meta = scene.meta().cables[i].pulley;
            let v = d.values(m, j, i);
            assert_eq!(
                d.cable_status[j * m + i],
                0,
                "node {j} cable {i}: converged"
            );
            // The stored numbers are the IK's (f32): whole unstrained length and tension.
            assert!((v[0] - lengths[i]).abs() <= 1e-6 * lengths[i], "length_m");
            assert!((v[3] - tau[i]).abs() <= 1e-6 * tau[i], "tension_n");
            let Some(pulley) = &cable.pulley else {
                // No pulley: from the anchor, the library's curve, no pulley numbers.
                assert!(meta.is_none() && d.pulley(m, j, i).iter().all(|x| x.is_nan()));
                let plane = CablePlane::with_up(&a, &end, &up).unwrap();
                let sol = solver[i].solve_tension(plane.x_m, plane.z_m, tau[i]);
                let lib = solver[i].curve_points(sol.h_n, sol.v_n, sol.length_m, k_pts);
                for (k, want) in lib.iter().enumerate().take(k_pts - 1).skip(1) {
                    let got = d.point(m, k_pts, j, i, k, &a, &up, 1.0);
                    assert!((got - plane.to_base(want)).norm() <= 4e-6 * (1.0 + plane.chord_m()));
                }
                continue;
            };
            worst.pulley_cables += 1;
            let meta = meta.expect("the pulley in the scene description");
            assert_eq!(meta.radius_m, pulley.radius_m);
            assert_eq!(Vector3::from(meta.axis), pulley.axis);
            let lib = library(robot, model, i, &end, tau[i]);
            assert!(lib.status.is_converged(), "library: {:?}", lib.status);
            let f = d.pulley(m, j, i);
            let (u, phi) = (Vector3::new(f[0], f[1], f[2]), f[3]);
            // The stored swivel is the library's, a unit vector normal to the axis.
            assert!((u - lib.swivel).norm() < 1e-6 && (u.norm() - 1.0).abs() < 1e-6);
            assert!(u.dot(&pulley.axis).abs() < 1e-6);
            assert!(
                (f[4] - lib.span.length_m).abs() <= 1e-6 * lib.span.length_m,
                "span length"
            );
            // C as the page rebuilds it: the library's tangent point, on the pulley circle
            // (distance r from the centre c = A + r û, in the pulley plane).
            let c_page = circle_point(&meta, &a, &u, phi);
            let err = (c_page - lib.tangent_point_m).norm();
            worst.tangent_point_m = worst.tangent_point_m.max(err);
            assert!(err < 2e-6, "node {j} cable {i}: C off by {err:e} m");
            let centre = a + u * pulley.radius_m;
            let normal = u.cross(&pulley.axis);
            for q in [c_page, lib.tangent_point_m] {
                assert!(((q - centre).norm() - pulley.radius_m).abs() < 1e-6 * pulley.radius_m);
                assert!((q - centre).dot(&normal).abs() < 1e-6 * pulley.radius_m);
            }
            // The wrapped arc from A (θ = π) to C (θ = φ): on the circle, its length the
            // library's wrap (what the tooltip shows, r (π − φ)).
            assert!((circle_point(&meta, &a, &u, std::f64::consts::PI) - a).norm() < 1e-12);
            for s in 0..=8 {
                let theta = std::f64::consts::PI + (phi - std::f64::consts::PI) * s as f64 / 8.0;
                let q = circle_point(&meta, &a, &u, theta);
                // (û is stored in f32: unit and normal to e to ~1e-7.)
                assert!(((q - centre).norm() - pulley.radius_m).abs() < 1e-6 * pulley.radius_m);
                assert!((q - centre).dot(&normal).abs() < 1e-6 * pulley.radius_m);
            }
            let wrap = pulley.radius_m * (std::f64::consts::PI - phi);
            worst.wrap_m = worst.wrap_m.max((wrap - lib.wrap_m).abs());
            assert!(
                (wrap - lib.wrap_m).abs() < 1e-6,
                "wrap {wrap} vs {}",
                lib.wrap_m
            );
            // The library's span starts at C; the drawn one is it, point for point, in chord
            // coordinates relative to C.
            let curve =
                solver[i].curve_points(lib.span.h_n, lib.span.v_n, lib.span.length_m, k_pts);
            let curve: Vec<Vector3<f64>> = curve.iter().map(|q| lib.plane.to_base(q)).collect();
            assert!((curve[0] - lib.tangent_point_m).norm() < 1e-9);
            assert!((curve[k_pts - 1] - end).norm() < 1e-6 * (1.0 + lib.span.arc_length_m));
            for (k, want) in curve.iter().enumerate().take(k_pts - 1).skip(1) {
                let got = d.point(m, k_pts, j, i, k, &c_page, &up, 1.0);
                let err = (got - want).norm();
                worst.curve_m = worst.curve_m.max(err);
                assert!(
                    err <= 4e-6 * (1.0 + lib.span.arc_length_m),
                    "node {j} cable {i} point {k}: {err:e} m"
                );
                let at = 2 * ((k_pts - 2) * (j * m + i) + (k - 1));
                worst.delta_m = worst.delta_m.max(d.curve[at + 1].abs());
            }
        }
    }
    worst
}

#[test]
fn spans_start_on_the_pulley_and_are_the_library_span_on_the_examples() {
    for (name, pose) in [
        ("tho8-pulleys", [0.3, 0.2, 1.2, 0.0, 0.0, 0.05]),
        ("large16-pulleys", [1.0, -2.0, 2.0, 0.05, 0.0, 0.0]),
    ] {
        let robot = example(name);
        for model in [
            CableModel::Catenary,
            CableModel::ElasticCatenary,
            CableModel::Straight,
            CableModel::Elastic,
        ] {
            let w = check(&robot, &[pose], model, 17);
            assert_eq!(w.pulley_cables, robot.cable_count());
            let sags = matches!(model, CableModel::Catenary | CableModel::ElasticCatenary);
            assert_eq!(
                w.delta_m > 1e-4,
                sags,
                "{name} {model:?}: largest |δ| {} m",
                w.delta_m
            );
            eprintln!("{name} {model:?}: {w:?}");
        }
    }
}

#[test]
fn spans_start_on_the_pulley_and_are_the_library_span_on_random_robots() {
    let mut rng = Rng::new(2202);
    let mut robots = 0;
    for (shape, axes) in [
        (RobotShape::Suspended, PulleyAxes::Vertical),
        (RobotShape::Suspended, PulleyAxes::Tilted),
        (RobotShape::FullyConstrained, PulleyAxes::Vertical),
        (RobotShape::FullyConstrained, PulleyAxes::Tilted),
    ] {
        for _ in 0..3 {
            let spec = random_robot_spec(&mut rng, shape, 8);
            let mut spec = with_random_pulleys(&spec, &mut rng, axes);
            // Some cables without pulley: those are drawn from their anchors.
            for c in spec.cables.iter_mut().step_by(3) {
                c.pulley = None;
            }
            let robot = Robot::from_spec(spec, "random.toml").unwrap();
            let mut ik = Pipeline::new(
                &robot,
                ik_settings(CableModel::ElasticCatenary, TensionReference::Mid),
            );
            let poses: Vec<[f64; 6]> = feasible_poses(&robot, &mut rng, 2, 400)
                .iter()
                .map(|p| p.to_array())
                // Poses the sagging IK solves (the straight feasibility has a 1 % margin).
                .filter(|p| ik.solve(&robot, p).status == IkStatus::Ok)
                .collect();
            if poses.is_empty() {
                continue;
            }
            for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
                let w = check(&robot, &poses, model, 17);
                assert!(w.pulley_cables > 0);
                eprintln!("random {shape:?} {axes:?} {model:?}: {w:?}");
            }
            robots += 1;
        }
    }
    assert!(
        robots >= 6,
        "only {robots} random robots had feasible poses"
    );
}

#[test]
fn the_drawn_span_leaves_the_pulley_along_its_tangent() {
    // 257 points: the first drawn segment is 1/256 of the span, so its direction is the
    // curve's tangent at C to ~1e-4 rad; the pulley's tangent there is sin φ û − cos φ e.
    let robot = example("tho8-pulleys");
    let k_pts = 257;
    let poses = [
        [0.3, 0.2, 1.2, 0.0, 0.0, 0.05],
        [-0.8, 0.6, 2.0, 0.0, 0.05, 0.0],
    ];
    let (scene, _) = scene_of(&robot, &poses, CableModel::Catenary, k_pts);
    let d = decode(&scene);
    let (m, up) = (robot.cable_count(), Vector3::z());
    let mut worst: f64 = 0.0;
    let mut chord_angle: f64 = 0.0;
    for j in 0..poses.len() {
        for (i, cable) in robot.cables().iter().enumerate() {
            let meta = scene.meta().cables[i].pulley.unwrap();
            let f = d.pulley(m, j, i);
            let (u, phi) = (Vector3::new(f[0], f[1], f[2]), f[3]);
            let c = circle_point(&meta, &cable.anchor_m, &u, phi);
            let tangent = u * phi.sin() - Vector3::from(meta.axis) * phi.cos();
            let first = (d.point(m, k_pts, j, i, 1, &c, &up, 1.0) - c).normalize();
            worst = worst.max(first.angle(&tangent));
            chord_angle = chord_angle.max((d.end(m, j, i) - c).normalize().angle(&tangent));
        }
    }
    assert!(
        worst < 5e-4,
        "first segment {worst:e} rad off the pulley's tangent"
    );
    // The sag turns the span away from its chord by far more: the check tells them apart.
    assert!(
        chord_angle > 20.0 * worst,
        "chord {chord_angle:e} rad, first segment {worst:e}"
    );
}

#[test]
fn massless_cables_run_straight_from_the_straight_tangent_point() {
    let robot = example("tho8-pulleys");
    let pose = [0.3, 0.2, 1.2, 0.0, 0.0, 0.05];
    for model in [CableModel::Straight, CableModel::Elastic] {
        let (scene, _) = scene_of(&robot, &[pose], model, 9);
        let d = decode(&scene);
        let m = robot.cable_count();
        for (i, c) in robot.cables().iter().enumerate() {
            let meta = scene.meta().cables[i].pulley.unwrap();
            let g =
                pulley_geometry(c.pulley.as_ref().unwrap(), &c.anchor_m, &d.end(m, 0, i)).unwrap();
            let f = d.pulley(m, 0, i);
            let cp = circle_point(&meta, &c.anchor_m, &Vector3::new(f[0], f[1], f[2]), f[3]);
            assert!((cp - g.tangent_point_m).norm() < 1e-6);
            let at = 2 * 7 * i;
            for k in 0..7 {
                assert!((d.curve[at + 2 * k] - (k + 1) as f64 / 8.0).abs() < 1e-6);
                assert!(d.curve[at + 2 * k + 1].abs() < 1e-12);
            }
        }
    }
}

#[test]
fn bad_nodes_over_pulleys_are_statuses_drawn_from_the_straight_tangent_point() {
    let robot = example("tho8-pulleys");
    let m = robot.cable_count();
    let k_pts = 5;
    let mut b = SceneBuilder::new(
        &robot,
        CableModel::Catenary,
        SceneSettings {
            curve_points: k_pts,
        },
    )
    .unwrap();
    let good = [0.0, 0.0, 1.5, 0.0, 0.0, 0.0];
    let mut one_nan = vec![300.0; m];
    one_nan[2] = f64::NAN;
    // Platform point inside cable 0's pulley: a pose error (the straight IK has no geometry).
    let a0 = robot.cables()[0].anchor_m - robot.cables()[0].attachment_m;
    let inside = [a0.x, a0.y, a0.z, 0.0, 0.0, 0.0];
    let nodes: [([f64; 6], &[f64]); 3] = [(good, &one_nan), (inside, &one_nan), (good, &one_nan)];
    for (pose, tensions) in nodes {
        b.push(&NodeInput {
            time_s: None,
            pose,
            tensions_n: tensions,
            status: IkStatus::Ok,
            message: None,
        });
    }
    let scene = b.finish(SceneLabels::default());
    let d = decode(&scene);
    assert_eq!(d.node_status, vec![0, 2, 0]);
    assert!(
        scene.meta().messages[0].1.contains("pulley"),
        "{:?}",
        scene.meta().messages
    );
    // Cable 2 without a tension: not solved, its chord from the straight geometry's C.
    let c = &robot.cables()[2];
    let g = pulley_geometry(c.pulley.as_ref().unwrap(), &c.anchor_m, &d.end(m, 0, 2)).unwrap();
    let f = d.pulley(m, 0, 2);
    assert_eq!(d.cable_status[2], NOT_SOLVED);
    assert!((Vector3::new(f[0], f[1], f[2]) - g.swivel).norm() < 1e-6);
    assert!((f[3] - g.phi_rad).abs() < 1e-6 && f[4].is_nan());
    assert!(d.values(m, 0, 2).iter().all(|x| x.is_nan()));
    // The others are solved; the error node has nothing, and the next node is whole again
    // (the straight IK's geometry of the error node is not reused).
    assert_eq!(d.cable_status[3], 0);
    assert!((0..m).all(|i| d.pulley(m, 1, i).iter().all(|x| x.is_nan())));
    assert!((0..m).all(|i| d.cable_status[m + i] == NOT_SOLVED));
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&d.pulley[..5 * m]), bits(&d.pulley[10 * m..15 * m]));
    assert_eq!(scene.summary().unsolved_cables, 1 + m + 1);
}

#[test]
fn a_robot_without_pulleys_has_no_pulley_data() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    let (scene, _) = scene_of(
        &robot,
        &[[0.3, 0.2, 1.2, 0.0, 0.0, 0.05]],
        CableModel::Catenary,
        17,
    );
    assert!(scene.meta().arrays.pulley.is_none());
    assert!(scene.meta().cables.iter().all(|c| c.pulley.is_none()));
    let json = scene.to_json();
    assert!(
        !json.contains("\"pulley\":\""),
        "no pulley array in the JSON"
    );
    assert_eq!(json.matches("\"pulley\":null").count(), 8);
    let page = cdpr_view::page::html(&scene);
    assert!(!page.contains("pulleyData") && !page.contains("//#"));
}

#[test]
fn a_page_with_pulleys_carries_their_drawing() {
    let robot = example("tho8-pulleys");
    let (scene, _) = scene_of(
        &robot,
        &[[0.3, 0.2, 1.2, 0.0, 0.0, 0.05]],
        CableModel::Catenary,
        17,
    );
    let page = cdpr_view::page::html(&scene);
    assert!(page.contains("pulleyData") && page.contains("updatePulleys()"));
    assert!(!page.contains("//#") && !page.contains("Pulley hook (issue #16)"));
    let json = scene.to_json();
    assert!(
        json.contains("\"pulley\":{\"radius_m\":0.03,\"axis\":["),
        "{}",
        &json[..600]
    );
}
