//! The scene data against the library: on random robots (anchors anywhere around a box) and
//! the built-ins, each stored curve point, rebuilt from its chord coordinates `(t, δ)`, is
//! the library's catenary point; the exaggeration scales only the deviation from the chord;
//! bad nodes become statuses; the page is one self-contained file.

mod common;

use nalgebra::Vector3;

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CablePlane};
use cdpr::pipeline::IkStatus;
use cdpr::tension::TensionReference;
use cdpr::{Robot, StraightIk};
use cdpr_testkit::{feasible_poses, random_robot, Rng, RobotShape};
use cdpr_view::{
    exaggerated, page, NodeInput, SceneBuilder, SceneLabels, SceneSettings, ViewError, NOT_SOLVED,
};

use common::{decode, ik_scene, normal, Decoded};

/// Rebuilt point k (1..K−1) of cable i at node j at exaggeration s.
fn rebuilt(
    d: &Decoded,
    robot: &Robot,
    k_pts: usize,
    j: usize,
    i: usize,
    k: usize,
    s: f64,
) -> Vector3<f64> {
    let up = CablePlane::up(robot.gravity_m_s2()).unwrap();
    let a = robot.cables()[i].anchor_m;
    d.point(robot.cable_count(), k_pts, j, i, k, &a, &up, s)
}

/// The library's curve of cable i for platform point `end` and tension `tau`.
fn library_curve(
    robot: &Robot,
    model: CableModel,
    i: usize,
    end: &Vector3<f64>,
    tau: f64,
    k: usize,
) -> Vec<Vector3<f64>> {
    let a = robot.cables()[i].anchor_m;
    let plane = CablePlane::new(&a, end, robot.gravity_m_s2()).unwrap();
    let solver = cable_solvers(robot, model)[i];
    let sol = solver.solve_tension(plane.x_m, plane.z_m, tau);
    assert!(sol.status.is_converged(), "cable {i}: {:?}", sol.status);
    solver
        .curve_points(sol.h_n, sol.v_n, sol.length_m, k)
        .iter()
        .map(|p| plane.to_base(p))
        .collect()
}

/// Builds a scene of `poses` with IK tensions (QPA, `reference`) and checks every stored
/// point against the library; returns the largest stored |δ| seen (to show sag was there).
fn check_robot(
    robot: &Robot,
    poses: &[[f64; 6]],
    model: CableModel,
    reference: TensionReference,
) -> f64 {
    let k_pts = 17;
    let (scene, tensions) = ik_scene(robot, poses, model, reference, k_pts);
    let d = decode(&scene);
    let m = robot.cable_count();
    let mut straight = StraightIk::new(robot);
    let mut worst_delta = 0.0_f64;
    for (j, p) in poses.iter().enumerate() {
        let (status, tau, lengths) = &tensions[j];
        assert_eq!(d.node_status[j], *status as u8);
        for (stored, given) in d.pose[6 * j..6 * j + 6].iter().zip(p) {
            assert!((stored - given).abs() <= 1e-6 * (1.0 + given.abs()));
        }
        straight
            .compute(robot, &cdpr::Pose::from_slice(p).unwrap())
            .unwrap();
        for i in 0..m {
            let end = straight.platform_point_m[i];
            let chord = (end - robot.cables()[i].anchor_m).norm();
            let lib = library_curve(robot, model, i, &end, tau[i], k_pts);
            assert_eq!(d.cable_status[j * m + i], 0, "converged");
            for (k, want) in lib.iter().enumerate().take(k_pts - 1).skip(1) {
                let got = rebuilt(&d, robot, k_pts, j, i, k, 1.0);
                let err = (got - want).norm();
                assert!(
                    err <= 4e-6 * (1.0 + chord),
                    "{}: node {j} cable {i} point {k}: {err:e} m",
                    robot.name()
                );
                let at = 2 * ((k_pts - 2) * (j * m + i) + (k - 1));
                worst_delta = worst_delta.max(d.curve[at + 1].abs());
            }
            // The stored numbers are the IK's (f32): its tension and unstrained length.
            let v = &d.cable[7 * (j * m + i)..7 * (j * m + i) + 7];
            assert!((v[3] - tau[i]).abs() <= 1e-6 * tau[i], "tension_n");
            assert!((v[0] - lengths[i]).abs() <= 1e-6 * lengths[i], "length_m");
        }
    }
    worst_delta
}

#[test]
fn curves_are_the_library_catenary_on_random_robots() {
    let mut rng = Rng::new(2201);
    let mut robots = 0;
    for shape in [RobotShape::Suspended, RobotShape::FullyConstrained] {
        for _ in 0..4 {
            let robot = random_robot(&mut rng, shape, 8);
            let poses: Vec<[f64; 6]> = feasible_poses(&robot, &mut rng, 3, 400)
                .iter()
                .map(|p| p.to_array())
                .collect();
            if poses.is_empty() {
                continue;
            }
            for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
                check_robot(&robot, &poses, model, TensionReference::Mid);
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
fn curves_are_the_library_catenary_on_the_builtins() {
    for (name, pose) in [
        ("tho8", [0.3, 0.2, 1.2, 0.0, 0.0, 0.05]),
        ("large16", [1.0, -2.0, 2.0, 0.05, 0.0, 0.0]),
        ("planar4", [0.1, 0.0, 1.0, 0.0, 0.05, 0.0]),
        ("camera4", [1.0, 0.5, 2.0, 0.0, 0.0, 0.0]),
    ] {
        let robot = cdpr::model::load_robot(name).unwrap();
        let delta = check_robot(&robot, &[pose], CableModel::Catenary, TensionReference::Min);
        assert!(
            delta > 1e-4,
            "{name}: the cables sag (largest |δ| {delta} m)"
        );
    }
}

#[test]
fn exaggeration_scales_only_the_deviation_from_the_chord() {
    let robot = cdpr::model::load_robot("large16").unwrap();
    let up = Vector3::z();
    let a = robot.cables()[0].anchor_m;
    let end = Vector3::new(0.5, 0.5, 2.5);
    let lib = library_curve(&robot, CableModel::Catenary, 0, &end, 300.0, 9);
    let c = end - a;
    for p in &lib[1..8] {
        let rel = p - a;
        let t = rel.dot(&c) / c.norm_squared();
        let foot = a + c * t;
        let n = normal(&a, &end, &up);
        let delta = rel.dot(&n);
        assert!(delta < 0.0, "a hanging cable lies below its chord");
        assert!((exaggerated(&a, &end, &up, t, delta, 1.0) - p).norm() < 1e-12);
        for s in [2.0, 10.0, 1000.0] {
            let q = exaggerated(&a, &end, &up, t, delta, s);
            // Same foot on the chord, s times the deviation.
            assert!(((q - foot) - (p - foot) * s).norm() < 1e-9 * s);
        }
    }
}

#[test]
fn bad_nodes_become_statuses_and_are_drawn_as_chords() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    let k_pts = 5;
    let mut b = SceneBuilder::new(
        &robot,
        CableModel::Catenary,
        SceneSettings {
            curve_points: k_pts,
        },
    )
    .unwrap();
    let good = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let t = vec![100.0; 8];
    let mut one_nan = t.clone();
    one_nan[3] = f64::NAN;
    let mut one_zero = t.clone();
    one_zero[5] = 0.0;
    let nodes: [([f64; 6], &[f64]); 4] = [
        ([f64::NAN, 0.0, 1.0, 0.0, 0.0, 0.0], &t),
        (good, &t[..6]),
        (good, &one_nan),
        (good, &one_zero),
    ];
    for (pose, tensions) in nodes {
        b.push(&NodeInput {
            time_s: Some(0.0),
            pose,
            tensions_n: tensions,
            status: IkStatus::Ok,
            message: None,
        });
    }
    let scene = b.finish(SceneLabels::default());
    let d = decode(&scene);
    let m = 8;
    assert_eq!(d.node_status, vec![2, 2, 0, 0]);
    let msgs = &scene.meta().messages;
    assert_eq!(msgs.len(), 2);
    assert!(msgs[0].1.contains("pose"), "{}", msgs[0].1);
    assert!(msgs[1].1.contains("expected 8 tensions"), "{}", msgs[1].1);
    assert!(
        d.end[..3].iter().all(|x| x.is_nan()),
        "no platform point for a bad pose"
    );
    let chord_like = |j: usize, i: usize| {
        let at = 2 * (k_pts - 2) * (j * m + i);
        (0..k_pts - 2).all(|k| {
            (d.curve[at + 2 * k] - (k + 1) as f64 / (k_pts - 1) as f64).abs() < 1e-7
                && d.curve[at + 2 * k + 1] == 0.0
        })
    };
    for i in 0..m {
        assert!(chord_like(0, i) && chord_like(1, i));
        assert_eq!(d.cable_status[i], NOT_SOLVED);
    }
    // One cable without a tension: not solved, drawn as its chord; the others are curves.
    assert_eq!(d.cable_status[2 * m + 3], NOT_SOLVED);
    assert!(chord_like(2, 3) && !chord_like(2, 2));
    assert!(d.cable[7 * (2 * m + 3)..7 * (2 * m + 4)]
        .iter()
        .all(|x| x.is_nan()));
    // A heavy cable at 0 N cannot hang: the solver's status is kept, no numbers.
    assert_ne!(d.cable_status[3 * m + 5], 0);
    assert!(chord_like(3, 5));
    assert_eq!(scene.summary().unsolved_cables, 8 + 8 + 1 + 1);
    assert_eq!(scene.summary().failed_nodes, 2);
    // Untimed as soon as one node is: here all are timed.
    assert!(scene.meta().arrays.time_s.is_some());
}

#[test]
fn pose_outside_the_motion_pattern_is_an_error_node() {
    let robot = cdpr::model::load_robot("planar4").unwrap();
    let mut b = SceneBuilder::new(&robot, CableModel::Straight, SceneSettings::default()).unwrap();
    b.push(&NodeInput {
        time_s: None,
        pose: [0.0, 0.3, 1.0, 0.0, 0.0, 0.0],
        tensions_n: &[20.0; 4],
        status: IkStatus::Ok,
        message: None,
    });
    let scene = b.finish(SceneLabels::default());
    assert_eq!(decode(&scene).node_status, vec![2]);
    assert!(
        scene.meta().messages[0].1.contains("y"),
        "{:?}",
        scene.meta().messages
    );
    assert!(scene.meta().arrays.time_s.is_none());
}

#[test]
fn curve_points_out_of_range_is_an_error() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    for k in [0, 2, 258] {
        let e = SceneBuilder::new(
            &robot,
            CableModel::Catenary,
            SceneSettings { curve_points: k },
        )
        .err();
        assert_eq!(e, Some(ViewError::CurvePoints { got: k }));
    }
}

#[test]
fn the_page_is_one_offline_file_and_embeds_in_an_iframe() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    let mut b = SceneBuilder::new(&robot, CableModel::Catenary, SceneSettings::default()).unwrap();
    b.push(&NodeInput {
        time_s: None,
        pose: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        tensions_n: &[150.0; 8],
        status: IkStatus::Ok,
        message: None,
    });
    let scene = b.finish(SceneLabels {
        title: "a </script> title & more".into(),
        ..SceneLabels::default()
    });
    let html = page::html(&scene);
    // Nothing is fetched: no external script, stylesheet, image or module.
    for needle in [
        "src=\"http",
        "href=\"http",
        "src='http",
        "import(\"http",
        "@import",
        "<link",
    ] {
        assert!(!html.contains(needle), "page refers to {needle}");
    }
    assert_eq!(
        html.matches("<script").count(),
        3,
        "scene JSON, three.js text, view module"
    );
    // The title is escaped in <title>, and the JSON cannot close its script element.
    assert!(html.contains("<title>a &lt;/script&gt; title &amp; more</title>"));
    let start = html.find("id=\"cdpr-scene\">").unwrap() + "id=\"cdpr-scene\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    let json: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
    assert_eq!(json["labels"]["title"], "a </script> title & more");
    assert_eq!(json["format"], "cdpr-view/1");
    assert!(
        json["cables"][0]["pulley"].is_null(),
        "the pulley hook is there, empty"
    );
    // An iframe's srcdoc, once unescaped, is the page.
    let frame = page::iframe(&html, "view", 600);
    let doc = &frame[frame.find("srcdoc=\"").unwrap() + 8..frame.rfind("\"></iframe>").unwrap()];
    let unescaped = doc
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    assert_eq!(unescaped, html);
}

/// The view sits beside the experiments, above the library only (ARCHITECTURE.md, "Crates"):
/// its one workspace dependency is `cdpr`, so any crate above the library (the CLI's report
/// today, the experiments if the report moves there) can use it without a cycle.
#[test]
fn the_view_depends_on_the_library_only() {
    let toml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let deps = toml
        .split("[dependencies]")
        .nth(1)
        .unwrap()
        .split("\n[")
        .next()
        .unwrap();
    let paths: Vec<&str> = deps.lines().filter(|l| l.contains("path =")).collect();
    assert_eq!(paths.len(), 1, "{paths:?}");
    assert!(paths[0].starts_with("cdpr = "), "{paths:?}");
}
