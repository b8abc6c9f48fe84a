//! A swivelling guide pulley at a cable's anchor (SPEC §7.3), as validated model data. The
//! geometry it gives a cable lives in [`crate::kinematics::pulley`] (straight cables) and
//! [`crate::cable::pulley`] (sagging cables).

use nalgebra::Vector3;

/// A guide pulley: the cable runs along the swivel axis (unit direction `e`) into the
/// pulley at the entry point `A` (the cable's `anchor_m`, on the axis), wraps round a circle
/// of radius `r` whose centre is `A + r û` (`û ⊥ e`, the swivel direction) and leaves it
/// tangentially towards the platform. The pulley turns freely about the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulley {
    /// Radius `r` to the cable's centre line, m (> 0).
    pub radius_m: f64,
    /// Unit direction `e` in which the cable runs along the swivel axis into the pulley.
    pub axis: Vector3<f64>,
}

impl Pulley {
    /// A pulley of radius `radius_m` (finite, > 0) and swivel axis `axis` (finite, non-zero;
    /// normalised here); `None` otherwise.
    pub fn new(radius_m: f64, axis: Vector3<f64>) -> Option<Pulley> {
        let n = axis.norm();
        let ok = radius_m.is_finite() && radius_m > 0.0 && n.is_finite() && n > 0.0;
        ok.then(|| Pulley {
            radius_m,
            axis: axis / n,
        })
    }

    /// `(|l⊥|, l·e)` for `l = M − A`: the platform point's distance from the swivel axis and
    /// its position along it, m.
    pub fn axis_coordinates(&self, entry_m: &Vector3<f64>, point_m: &Vector3<f64>) -> (f64, f64) {
        let l = point_m - entry_m;
        let along = l.dot(&self.axis);
        ((l - self.axis * along).norm(), along)
    }

    /// Distance `d = |M − c|` from the pulley centre to the platform point `M` (the centre
    /// turns with the swivel, which faces `M`: `c = A + r û`, `û = l⊥/|l⊥|`), m. The cable can
    /// leave the pulley towards `M` only if `d > r`.
    pub fn centre_distance(&self, entry_m: &Vector3<f64>, point_m: &Vector3<f64>) -> f64 {
        let (radial, along) = self.axis_coordinates(entry_m, point_m);
        (radial - self.radius_m).hypot(along)
    }
}
