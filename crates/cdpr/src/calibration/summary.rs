//! The numbers of the report: pose errors before and after, and per-cable summaries at the
//! estimate for naming unidentifiable directions.

use nalgebra::Vector3;

use super::residuals::{pose_errors, Evaluation, Problem};
use super::{BeforeAfter, Measurement, PoseErrors};
use crate::{Pose, Robot};

/// Per cable: mean unit direction platform → anchor, mean tension and mean commanded length
/// over the measurements at the nominal model.
pub(super) fn cable_summary(
    robot: &Robot,
    meas: &[&Measurement],
    ev: &Evaluation,
) -> Vec<(Vector3<f64>, f64, f64)> {
    let count = meas.len().max(1) as f64;
    (0..robot.cable_count())
        .map(|i| {
            let c = &robot.cables()[i];
            let mut u = Vector3::zeros();
            let (mut t, mut l) = (0.0, 0.0);
            for (j, m) in meas.iter().enumerate() {
                let p = ev.poses[j].position_m + ev.poses[j].rotation() * c.attachment_m;
                u += (c.anchor_m - p).normalize();
                t += ev.tensions_n[j].get(i).copied().unwrap_or(0.0);
                l += m.lengths_m[i];
            }
            let n = u.norm();
            (if n > 0.0 { u / n } else { u }, t / count, l / count)
        })
        .collect()
}

/// `(rms position, max position, rms orientation)` of predicted against measured poses.
pub(super) fn errors(meas: &[&Measurement], poses: &[Pose]) -> (f64, f64, f64) {
    let (mut sp, mut mp, mut sr) = (0.0, 0.0_f64, 0.0);
    for (m, p) in meas.iter().zip(poses) {
        let (dp, dr) = pose_errors(p, &m.pose);
        sp += dp * dp;
        mp = mp.max(dp);
        sr += dr * dr;
    }
    let n = meas.len().max(1) as f64;
    ((sp / n).sqrt(), mp, (sr / n).sqrt())
}

/// Pose errors of `meas` with the nominal model and with the parameters `theta`, each
/// forward problem started at the measured pose.
pub(super) fn compare(problem: &Problem, meas: &[&Measurement], theta: &[f64]) -> PoseErrors {
    let zero = vec![0.0; theta.len()];
    let mut before = Vec::new();
    let mut after = Vec::new();
    let mut ok = Vec::new();
    for m in meas {
        let one = [*m];
        let guess = [m.pose];
        let b = problem.evaluate(&zero, &one, &guess, false);
        let a = problem.evaluate(theta, &one, &guess, false);
        if let (Ok(b), Ok(a)) = (b, a) {
            before.push(b.poses[0]);
            after.push(a.poses[0]);
            ok.push(*m);
        }
    }
    let (b, a) = (errors(&ok, &before), errors(&ok, &after));
    PoseErrors {
        measurements: ok.len(),
        failed: meas.len() - ok.len(),
        rms_position_m: BeforeAfter {
            before: b.0,
            after: a.0,
        },
        max_position_m: BeforeAfter {
            before: b.1,
            after: a.1,
        },
        rms_orientation_rad: BeforeAfter {
            before: b.2,
            after: a.2,
        },
    }
}
