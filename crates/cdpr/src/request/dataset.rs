//! The options of the surrogate data sets (`cdpr dataset`, `cdpr.icspa_dataset`,
//! `Robot.cspa_dataset`): sample counts and pose boxes.

use super::{Opt, RequestError};
use crate::surrogate::PoseBox;

/// `samples`: at least one draw.
pub fn samples(n: usize) -> Result<usize, RequestError> {
    if n == 0 {
        return Err(RequestError::new(Opt::new("samples"), "must be at least 1"));
    }
    Ok(n)
}

/// A pose box from six `(lo, hi)` ranges (m, rad): finite, `lo ≤ hi`. `option` names it
/// (`--box`, or a label such as `box metadata`).
pub fn pose_box(ranges: &[(f64, f64)], option: Opt) -> Result<PoseBox, RequestError> {
    let b: [(f64, f64); 6] = ranges.try_into().map_err(|_| {
        RequestError::new(
            option,
            format!(
                "expected 6 comma-separated ranges lo:hi (x,y,z,rx,ry,rz), got {}",
                ranges.len()
            ),
        )
    })?;
    for (k, &(lo, hi)) in b.iter().enumerate() {
        pose_range(k, lo, hi, option)?;
    }
    Ok(PoseBox(b))
}

/// Range `k` (0-based) `(lo, hi)` of a pose box: finite, `lo ≤ hi`.
pub fn pose_range(k: usize, lo: f64, hi: f64, option: Opt) -> Result<(f64, f64), RequestError> {
    if let Some(v) = [lo, hi].into_iter().find(|v| !v.is_finite()) {
        return Err(RequestError::new(
            option,
            format!("`{v}` in range {} is not a finite number", k + 1),
        ));
    }
    if lo > hi {
        return Err(RequestError::new(
            option,
            format!("range {} has lo > hi ({lo} > {hi})", k + 1),
        ));
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::super::Frontend;
    use super::*;

    #[test]
    fn boxes_and_samples() {
        let b = [
            (-1.0, 1.0),
            (-1.0, 1.0),
            (0.5, 1.5),
            (0.0, 0.0),
            (0.0, 0.0),
            (0.0, 0.0),
        ];
        assert_eq!(pose_box(&b, Opt::new("box")).unwrap(), PoseBox(b));
        let mut bad = b;
        bad[2] = (2.0, 1.0);
        assert_eq!(
            pose_box(&bad, Opt::new("box"))
                .unwrap_err()
                .message(Frontend::Python),
            "box=: range 3 has lo > hi (2 > 1)"
        );
        assert_eq!(
            pose_box(&b[..2], Opt::new("box")).unwrap_err().to_string(),
            "--box: expected 6 comma-separated ranges lo:hi (x,y,z,rx,ry,rz), got 2"
        );
        assert_eq!(
            samples(0).unwrap_err().to_string(),
            "--samples: must be at least 1"
        );
    }
}
