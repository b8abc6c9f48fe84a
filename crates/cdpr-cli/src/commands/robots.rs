//! `cdpr robots`.

use cdpr::model::{builtin, builtin_names};

use crate::error::CliError;

/// Lists the built-in robots with their motion pattern, cable count and frame size.
pub fn run() -> Result<(), CliError> {
    println!(
        "{:<10} {:<6} {:>6}  {:>8}  {:<22}",
        "name", "motion", "cables", "mass_kg", "anchor box (m)"
    );
    for name in builtin_names() {
        let r =
            builtin(name).ok_or_else(|| CliError::Internal(format!("built-in {name} missing")))?;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for c in r.cables() {
            for k in 0..3 {
                lo[k] = lo[k].min(c.anchor_m[k]);
                hi[k] = hi[k].max(c.anchor_m[k]);
            }
        }
        let dims = format!("{} x {} x {}", hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
        println!(
            "{:<10} {:<6} {:>6}  {:>8}  {:<22}",
            r.name(),
            r.motion().name(),
            r.cable_count(),
            r.platform().mass_kg,
            dims
        );
    }
    Ok(())
}
