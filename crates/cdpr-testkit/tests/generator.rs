//! The generator makes valid, varied robots, and enough of their random poses are feasible
//! for property tests to have material.

use cdpr_testkit::{feasible_poses, random_robot, random_robot_spec, Rng, RobotShape};

#[test]
fn robots_are_valid_and_varied() {
    let mut rng = Rng::new(1);
    let mut zero_min = 0;
    let mut heights_differ = 0;
    for k in 0..200 {
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let m = 6 + k % 7;
        let spec = random_robot_spec(&mut rng, shape, m);
        let robot = cdpr::Robot::from_spec(spec, "random.toml").expect("valid");
        assert_eq!(robot.cable_count(), m);
        if robot.tension_min_n().iter().all(|&t| t == 0.0) {
            zero_min += 1;
        }
        let z: Vec<f64> = robot.cables().iter().map(|c| c.anchor_m.z).collect();
        let top = z.iter().cloned().fold(f64::MIN, f64::max);
        if z.iter()
            .filter(|&&h| (top - h).abs() < 0.3 * top)
            .any(|&h| (top - h).abs() > 1e-3)
        {
            heights_differ += 1;
        }
    }
    assert!(zero_min > 40, "zero minimum tension in {zero_min} of 200");
    assert!(
        heights_differ > 150,
        "uneven anchor heights in {heights_differ} of 200"
    );
}

#[test]
fn enough_feasible_poses() {
    let mut rng = Rng::new(2);
    let mut robots_with_poses = 0;
    for k in 0..40 {
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let robot = random_robot(&mut rng, shape, 8);
        let poses = feasible_poses(&robot, &mut rng, 10, 400);
        if !poses.is_empty() {
            robots_with_poses += 1;
        }
    }
    eprintln!("robots with feasible poses: {robots_with_poses} of 40");
    assert!(
        robots_with_poses >= 20,
        "only {robots_with_poses} of 40 robots have feasible poses"
    );
}
