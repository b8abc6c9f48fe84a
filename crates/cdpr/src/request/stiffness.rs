//! The options of `cdpr stiffness` / `cdpr.stiffness` (SPEC §7.5): the pipeline that gives
//! the lengths held fixed (as for `ik`, without surrogates and straight cables, and without
//! the extra wrench in its load) and the small extra wrench whose displacement is reported.

use super::{opt, Arg, IkOptions, RequestError};
use crate::cable::CableModel;
use crate::stiffness::StiffnessSettings;
use crate::Robot;

/// The options as the front ends receive them (defaults of both: `qpa`, `min`,
/// `elastic-catenary`, `coupled`, no payload, no wrench).
#[derive(Debug, Clone, Copy)]
pub struct StiffnessOptions<'a> {
    /// The pipeline's options; its `wrench` is the perturbation `δw`, not part of the load
    /// the lengths are computed for.
    pub ik: IkOptions<'a>,
}

impl StiffnessOptions<'_> {
    /// The settings for `robot`: the pipeline's (checked as for `ik`), refusing straight
    /// cables (rigid) and surrogates (no end-force derivative), and `δw`.
    pub fn settings(&self, robot: &Robot) -> Result<StiffnessSettings, RequestError> {
        let cable = self.ik.cable;
        if cable.starts_with("icspa:") || cable.starts_with("cspa:") {
            return Err(RequestError::about(opt::CABLE)
                .opt_value(opt::CABLE, cable)
                .text(": a surrogate predicts sag only, not the cable's stiffness; use elastic, catenary or elastic-catenary"));
        }
        let ik = IkOptions {
            wrench: None,
            ..self.ik
        };
        let pipeline = ik.settings(robot)?;
        if pipeline.cable == CableModel::Straight {
            return Err(RequestError::about(opt::CABLE)
                .opt_value(opt::CABLE, "straight")
                .text(": massless inextensible cables are rigid (no finite stiffness); use elastic, catenary or elastic-catenary"));
        }
        let wrench = self
            .ik
            .wrench
            .map(|w: Arg<'_>| w.array::<6>(opt::WRENCH))
            .transpose()?;
        Ok(StiffnessSettings { pipeline, wrench })
    }
}

#[cfg(test)]
mod tests {
    use super::super::Frontend;
    use super::*;
    use crate::model::builtin;
    use crate::sag::Coupling;
    use crate::tension::TensionMethod;

    fn options(cable: &str) -> StiffnessOptions<'_> {
        StiffnessOptions {
            ik: IkOptions {
                tension: TensionMethod::Qpa,
                tension_ref: Arg::Text("min"),
                cable,
                coupling: "coupled",
                payload_kg: 3.0,
                wrench: Some(Arg::Text("0,0,-10,0,0,0")),
            },
        }
    }

    #[test]
    fn the_wrench_is_the_perturbation_not_the_load() {
        let robot = builtin("tho8").unwrap();
        let s = options("elastic-catenary").settings(&robot).unwrap();
        assert_eq!(s.wrench, Some([0.0, 0.0, -10.0, 0.0, 0.0, 0.0]));
        assert_eq!(s.pipeline.load.wrench, [0.0; 6]);
        assert_eq!(s.pipeline.load.payload_kg, 3.0);
        assert_eq!(s.pipeline.coupling, Coupling::Coupled);
    }

    #[test]
    fn straight_and_surrogates_are_refused() {
        let robot = builtin("tho8").unwrap();
        let e = options("straight").settings(&robot).unwrap_err();
        assert!(e
            .message(Frontend::Cli)
            .starts_with("--cable straight: massless"));
        let e = options("icspa:models/icspa.json")
            .settings(&robot)
            .unwrap_err();
        assert!(e
            .message(Frontend::Python)
            .starts_with("cable='icspa:models/icspa.json'"));
        let mut o = options("elastic");
        o.ik.wrench = Some(Arg::Text("1,2"));
        assert!(o
            .settings(&robot)
            .unwrap_err()
            .message(Frontend::Cli)
            .starts_with("--wrench"));
    }
}
