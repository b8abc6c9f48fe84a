//! The commands of the simulation: each compensation gives exactly the `ik` pipeline's
//! lengths, and the momentum rate enters as an extra wrench; coupled inverse dynamics along a
//! trajectory keeps the catenary equilibrium.

use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::simulation::{Command, Compensation};
use cdpr::statics::Load;
use cdpr::tension::TensionSettings;
use cdpr::trajectory::{
    plan, InverseDynamics, InverseDynamicsSettings, Path, Sampling, TrajectorySettings,
};
use cdpr::Pose;
use nalgebra::{Vector3, Vector6};

fn ik(cable: CableModel, coupling: Coupling, load: Load) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings::default(),
        cable,
        coupling,
        coupled: CoupledSettings::default(),
        load,
        warm_start: false,
        surrogate: None,
    }
}

#[test]
fn commands_are_the_ik_lengths_of_each_model() {
    let robot = builtin("tho8").unwrap();
    let pose = [0.3, -0.2, 1.1, 0.01, -0.02, 0.03];
    let load = Load {
        payload_kg: 10.0,
        wrench: [0.0; 6],
    };
    let cases = [
        (
            Compensation::None,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
        (
            Compensation::Trda,
            CableModel::Catenary,
            Coupling::Decoupled,
        ),
        (
            Compensation::ElasticTrda,
            CableModel::ElasticCatenary,
            Coupling::Decoupled,
        ),
        (
            Compensation::Coupled,
            CableModel::ElasticCatenary,
            Coupling::Coupled,
        ),
    ];
    let p = Pose::from_slice(&pose).unwrap();
    for (comp, cable, coupling) in cases {
        let settings = comp.pipeline_settings(TensionSettings::default(), load, None);
        assert_eq!(comp.cable(), (cable, coupling));
        let mut model = Pipeline::new(&robot, settings);
        let mut report = model.empty_report();
        model.solve_with_momentum(&robot, &p, &Vector6::zeros(), &mut report);
        let c = Command::from_report(&report, 8);
        let r = Pipeline::new(&robot, ik(cable, coupling, load)).solve(&robot, &pose);
        assert_eq!(c.status, IkStatus::Ok);
        for (a, b) in c.length_m.iter().zip(&r.cables) {
            assert!(
                (a - b.length_m).abs() <= 1e-11,
                "{}: {a} vs {}",
                comp.name(),
                b.length_m
            );
        }
        if comp == Compensation::None {
            for (a, b) in c.length_m.iter().zip(&r.cables) {
                assert!(
                    (a - b.chord_m).abs() <= 1e-14 * b.chord_m,
                    "chord {a} vs {}",
                    b.chord_m
                );
            }
        }
        // A momentum rate M v̇ + C v is the same as the opposite extra wrench.
        let rate = Vector6::new(5.0, -3.0, 40.0, 1.0, -2.0, 0.5);
        model.solve_with_momentum(&robot, &p, &rate, &mut report);
        let c = Command::from_report(&report, 8);
        // The load of the settings is left as it was.
        assert_eq!(model.settings().load, load);
        let shifted = Load {
            payload_kg: 10.0,
            wrench: [-5.0, 3.0, -40.0, -1.0, 2.0, -0.5],
        };
        let r = Pipeline::new(&robot, ik(cable, coupling, shifted)).solve(&robot, &pose);
        for (a, b) in c.tension_n.iter().zip(&r.cables) {
            assert!(
                (a - b.tension_n).abs() <= 1e-8 * b.tension_n,
                "{}",
                comp.name()
            );
        }
    }
}

#[test]
fn coupled_inverse_dynamics_along_a_circle() {
    let robot = builtin("tho8").unwrap();
    let circle = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.6,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let settings = TrajectorySettings {
        sampling: Sampling::Nodes(10),
        ..Default::default()
    };
    let traj = plan(&circle, &settings).unwrap();
    let settings = InverseDynamicsSettings {
        pipeline: ik(
            CableModel::ElasticCatenary,
            Coupling::Coupled,
            Load::default(),
        ),
        home_length_m: None,
    };
    let r = InverseDynamics::new(&robot, settings)
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(r.nodes.len(), 10);
    assert_eq!(r.failed_nodes, 0);
    assert_eq!(r.cable_model, "elastic-catenary");
    assert_eq!(r.coupling, Coupling::Coupled);
    assert!(r.max_tension_step_n > 0.0);
    for n in &r.nodes {
        assert!(n.residual_n <= 1e-8, "{}", n.residual_n);
        for (l, c) in n.length_m.iter().zip(&n.chord_m) {
            assert!(l != c);
        }
    }
    // Home lengths are the first node's: the first winch angles are zero.
    assert!(r.nodes[0].motor_angle_rad.iter().all(|a| *a == 0.0));
}
