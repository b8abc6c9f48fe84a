//! The stiffness kernels allocate nothing (house rule 5): a counting global allocator around
//! `K`, its reduction to the pattern, the modes and the smallest translational stiffness on
//! 64 tho8 poses, and around the whole `StiffnessSolver::stiffness` (coupled sag IK included)
//! once its buffers exist.

use cdpr::cable::{cable_solvers, CableModel, CableSolution};
use cdpr::dynamics::RigidBody;
use cdpr::model::builtin;
use cdpr::pipeline::Pipeline;
use cdpr::sag::stiffness::{
    analyse, min_translational_stiffness, tangent_stiffness, PatternMatrix,
};
use cdpr::statics::Load;
use cdpr::stiffness::{StiffnessSettings, StiffnessSolver};
use cdpr::Pose;
use cdpr_testkit::alloc::{allocations, CountingAlloc};

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn poses() -> Vec<[f64; 6]> {
    (0..64)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 64.0;
            [
                a.cos(),
                a.sin(),
                1.0 + 0.1 * (3.0 * a).sin(),
                0.02 * a.sin(),
                0.02 * a.cos(),
                0.0,
            ]
        })
        .collect()
}

#[test]
fn stiffness_kernels_do_not_allocate() {
    let robot = builtin("tho8").unwrap();
    let mut solver = StiffnessSolver::new(&robot, StiffnessSettings::default());
    let solved: Vec<(Pose, Vec<CableSolution>)> = poses()
        .iter()
        .map(|p| {
            solver.stiffness(&robot, p).unwrap();
            (
                Pose::from_slice(p).unwrap(),
                solver.pipeline().cable_solutions().to_vec(),
            )
        })
        .collect();
    let solvers = cable_solvers(&robot, CableModel::ElasticCatenary);
    let body = RigidBody::for_robot(&robot, &Load::default());
    let before = allocations();
    let mut sum = 0.0;
    for (pose, cables) in &solved {
        let k6 = tangent_stiffness(&robot, pose, &solvers, cables, |_| None).unwrap();
        let k = PatternMatrix::reduce(robot.motion(), &k6);
        let m = PatternMatrix::reduce(robot.motion(), &body.mass_matrix(&pose.rotation()));
        let a = analyse(robot.motion(), &k, &m).unwrap();
        sum += a.frequencies_hz[0] + min_translational_stiffness(robot.motion(), &k).unwrap();
    }
    assert_eq!(allocations() - before, 0, "kernels allocated");
    assert!(sum > 0.0);
    // The whole solver adds nothing to what its pipeline (the coupled sag IK) allocates.
    let ps = poses();
    let mut pipeline = Pipeline::new(&robot, StiffnessSettings::default().pipeline);
    let mut report = pipeline.empty_report();
    pipeline.solve_into(&robot, &ps[0], &mut report);
    let before = allocations();
    for p in &ps {
        pipeline.solve_into(&robot, p, &mut report);
    }
    let by_pipeline = allocations() - before;
    let before = allocations();
    for p in &ps {
        sum += solver.stiffness(&robot, p).unwrap().stiffness.get(0, 0);
    }
    let by_solver = allocations() - before;
    eprintln!(
        "64 poses: the coupled pipeline allocates {by_pipeline} times, the stiffness adds {}",
        by_solver as i64 - by_pipeline as i64
    );
    assert_eq!(
        by_solver, by_pipeline,
        "StiffnessSolver::stiffness allocated"
    );
    assert!(sum > 0.0);
}
