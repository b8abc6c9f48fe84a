//! `TensionSolver::solve` allocates nothing after construction (house rule 5): a counting
//! global allocator around a 126-pose tho8 trajectory, for every method.

use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus,
};
use cdpr::{Pose, StraightIk};
use cdpr_testkit::alloc::{allocations, CountingAlloc};

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

#[test]
fn solve_does_not_allocate() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let mut ik = StraightIk::new(&robot);
    let mut w = vec![0.0; 6];
    let poses: Vec<Pose> = (0..126)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 126.0;
            // Includes poses outside the feasible workspace (z up to 3.5 m).
            Pose::from_slice(&[
                0.8 * t.cos(),
                0.8 * t.sin(),
                1.0 + 2.5 * (t.sin()).max(0.0),
                0.0,
                0.0,
                0.05 * t.sin(),
            ])
            .unwrap()
        })
        .collect();
    let methods = [
        (TensionMethod::Dsa, TensionReference::Min),
        (TensionMethod::Qpa, TensionReference::Min),
        (TensionMethod::Qpa, TensionReference::Mid),
        (TensionMethod::Qpa, TensionReference::Given(vec![100.0; 8])),
        (TensionMethod::ClosedForm, TensionReference::Min),
        (TensionMethod::ImprovedClosedForm, TensionReference::Min),
    ];
    for (method, reference) in methods {
        let mut solver = TensionSolver::new(TensionSettings { method, reference }, 6, 8);
        let mut out = TensionSolution::new(8);
        let mut statuses = [0usize; 2];
        let before = allocations();
        for (k, pose) in poses.iter().enumerate() {
            ik.compute(&robot, pose).unwrap();
            let w6 = external_wrench(&robot, &ik.rotation, &Load::default());
            reduce_wrench(&robot, &w6, &mut w);
            let p = TensionProblem {
                structure: &ik.structure,
                wrench: &w,
                tension_min_n: &lo,
                tension_max_n: &hi,
            };
            solver.solve(&p, &mut out);
            statuses[usize::from(out.status == TensionStatus::Feasible)] += 1;
            if k % 40 == 0 {
                solver.reset_warm_start();
            }
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{method:?}: {} allocations",
            after - before
        );
        assert!(statuses[1] > 0, "{method:?}: some poses feasible");
    }
}
