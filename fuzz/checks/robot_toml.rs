// The robot-file check shared by the cargo-fuzz target `robot_toml` and the stable replay
// test crates/cdpr/tests/fuzz_robot_toml.rs (included there with `include!`).

/// Any text loads or gives an error naming the file; a loaded robot prints as TOML that
/// loads to the same robot, and its straight IK and tension solve under the anchors'
/// centroid return with a status (finite tensions when feasible). Never a panic.
pub fn check_robot_toml(data: &[u8]) {
    use cdpr::statics::{external_wrench, reduce_wrench, Load};
    use cdpr::tension::{TensionProblem, TensionSettings, TensionSolution, TensionSolver};
    use cdpr::{Pose, Robot, StraightIk};

    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let robot = match Robot::from_toml(text, "fuzz.toml") {
        Ok(r) => r,
        Err(e) => {
            assert!(e.to_string().contains("fuzz.toml"), "{e}");
            return;
        }
    };
    let again = Robot::from_toml(&robot.to_toml(), "again.toml").expect("round trip loads");
    assert_eq!(again.spec(), robot.spec(), "round trip changed the robot");
    let m = robot.cable_count();
    let mut q = [0.0; 6];
    for cable in robot.cables() {
        for (v, a) in q.iter_mut().zip(cable.anchor_m.iter()) {
            *v += a / m as f64;
        }
    }
    q[2] -= 1.0;
    for (k, v) in q.iter_mut().enumerate() {
        if !robot.motion().rows().contains(&k) {
            *v = 0.0;
        }
    }
    let Ok(pose) = Pose::from_slice(&q) else {
        return;
    };
    let mut ik = StraightIk::new(&robot);
    if ik.compute(&robot, &pose).is_err() {
        return;
    }
    let mut w = vec![0.0; robot.dof()];
    reduce_wrench(
        &robot,
        &external_wrench(&robot, &ik.rotation, &Load::default()),
        &mut w,
    );
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let problem = TensionProblem {
        structure: &ik.structure,
        wrench: &w,
        tension_min_n: &lo,
        tension_max_n: &hi,
    };
    let mut solver = TensionSolver::new(TensionSettings::default(), robot.dof(), m);
    let mut out = TensionSolution::new(m);
    solver.solve(&problem, &mut out);
    if out.status.is_feasible() {
        assert!(out.tensions_n.iter().all(|t| t.is_finite()));
        assert!(out.residual_n.is_finite());
    }
}
