//! Motion patterns (SPEC §1): which wrench rows and pose components a robot has.

crate::named_enum! {
    /// The degrees of freedom of the platform.
    pub enum Motion: "motion pattern" {
        /// 6 DOF: rows fx, fy, fz, mx, my, mz.
        Spatial6 = "3R3T",
        /// Rotation about the platform z axis left free: rows fx, fy, fz, mx, my.
        Spatial5 = "2R3T",
        /// Point mass: rows fx, fy, fz.
        Point3 = "3T",
        /// Planar in the x–z plane: rows fx, fz, my.
        Planar3 = "1R2T",
        /// Planar point in x–z: rows fx, fz.
        Planar2 = "2T",
    }
}

/// Names of the six pose / wrench components, in order.
pub const POSE_COMPONENTS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

impl Motion {
    /// Indices (0..6) of the wrench rows of `A` the pattern keeps; the same indices are the
    /// pose components `[x, y, z, rx, ry, rz]` the pattern may move.
    pub fn rows(self) -> &'static [usize] {
        match self {
            Motion::Spatial6 => &[0, 1, 2, 3, 4, 5],
            Motion::Spatial5 => &[0, 1, 2, 3, 4],
            Motion::Point3 => &[0, 1, 2],
            Motion::Planar3 => &[0, 2, 4],
            Motion::Planar2 => &[0, 2],
        }
    }

    /// Number of degrees of freedom `n` (rows of `A`).
    pub fn dof(self) -> usize {
        self.rows().len()
    }

    /// Whether the pattern has rotational freedom that the platform geometry matters for.
    pub fn has_rotation(self) -> bool {
        self.rows().iter().any(|&r| r >= 3)
    }
}
