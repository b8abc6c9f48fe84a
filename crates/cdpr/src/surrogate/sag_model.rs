//! The surrogates as the pipeline's [`SagModel`]: a prediction of each cable's
//! `sag_correction_m` replaces the per-cable TRDA solve.
//!
//! Per cable: `sag_correction_m` = the prediction, `length_m = arc_length_m = chord + sag`
//! (the surrogates learn the inextensible catenary), `elongation_m = 0`, `max_deflection_m`
//! and `tension_anchor_n` = NaN (a surrogate does not know them), and the end force is the
//! straight one `τ u` (so the equilibrium residual the pipeline reports is that of the
//! straight cable forces). A prediction that is not finite, or a tension that is not
//! positive, gives the cable the status `invalid_input`.

use super::SagPredictor;
use crate::cable::{CableModel, CableSolution, CableStatus, SagInputs, SagModel, SagScratch};
use crate::Robot;

/// Scratch of a surrogate: the ANFIS buffers and the per-cable predictions.
struct SurrogateScratch {
    anfis: anfis::Scratch,
    sag: Vec<f64>,
}

impl SagModel for SagPredictor {
    fn name(&self) -> &'static str {
        SagPredictor::name(self)
    }

    fn exact_model(&self) -> Option<CableModel> {
        None
    }

    fn check(&self, robot: &Robot) -> Result<(), String> {
        match self {
            SagPredictor::Cspa(m) if m.cable_count() != robot.cable_count() => Err(format!(
                "CSPA model has {} cables, robot `{}` has {}",
                m.cable_count(),
                robot.name(),
                robot.cable_count()
            )),
            _ => Ok(()),
        }
    }

    fn scratch(&self) -> SagScratch {
        Box::new(SurrogateScratch {
            anfis: SagPredictor::scratch(self),
            sag: Vec::new(),
        })
    }

    fn solve(
        &self,
        inputs: &SagInputs,
        _warm: bool,
        scratch: &mut SagScratch,
        out: &mut [CableSolution],
    ) -> Option<bool> {
        if !scratch.is::<SurrogateScratch>() {
            *scratch = SagModel::scratch(self);
        }
        let s = scratch
            .downcast_mut::<SurrogateScratch>()
            .expect("scratch replaced above");
        let m = out.len();
        s.sag.resize(m, f64::NAN);
        let mut in_domain = true;
        match self {
            SagPredictor::Cspa(model) => {
                in_domain = model.predict_into(inputs.pose, &mut s.anfis, &mut s.sag);
            }
            SagPredictor::Icspa(model) => {
                for i in 0..m {
                    let plane = &inputs.planes[i];
                    let p = model.predict_weight(
                        inputs.chords_m[i],
                        plane.x_m,
                        plane.z_m,
                        inputs.tensions_n[i],
                        inputs.params[i].weight_per_m_n,
                        &mut s.anfis,
                    );
                    s.sag[i] = p.sag_correction_m;
                    in_domain &= p.in_domain;
                }
            }
        }
        for (i, c) in out.iter_mut().enumerate() {
            let plane = &inputs.planes[i];
            let chord = inputs.chords_m[i];
            let tau = inputs.tensions_n[i];
            let sag = s.sag[i];
            let ok = sag.is_finite() && tau.is_finite() && tau > 0.0;
            c.status = if ok {
                CableStatus::Converged
            } else {
                CableStatus::InvalidInput
            };
            c.model = CableModel::Catenary;
            c.h_n = tau * plane.x_m / chord;
            c.v_n = tau * plane.z_m / chord;
            c.x_m = plane.x_m;
            c.z_m = plane.z_m;
            c.chord_m = chord;
            c.length_m = chord + sag;
            c.arc_length_m = chord + sag;
            c.sag_correction_m = sag;
            c.elongation_m = 0.0;
            c.max_deflection_m = f64::NAN;
            c.tension_n = tau;
            c.tension_anchor_n = f64::NAN;
            c.residual = 0.0;
            c.iterations = 0;
        }
        Some(in_domain)
    }
}
