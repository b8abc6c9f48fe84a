//! Extrapolating a solution along a trajectory from the last converged ones: the warm
//! starts of the coupled inverse kinematics (coordinates: the cables' end points) and of the
//! sagging forward kinematics (coordinates: the unstrained lengths).

/// Lagrange weights of the last `count` (1–3) stored solutions, newest first, for a new
/// point. `point(k, j)` is coordinate `k` (of `len`, `D` components each) of the new point
/// (`j = 0`) or of stored solution `j` (1 the newest, 3 the oldest; only `j ≤ count` is
/// asked for). The stored solutions are placed along the trajectory by the distances between
/// their coordinates, the new point by its projection `t` on the last step `d₁`: weights
/// `[(t + d₁)/d₁, −t/d₁, 0]` (the line through the newest two), or with three the quadratic
/// through them where the step before, `d₂`, is within a factor 2 of `d₁`. A step that does
/// not go on along the trajectory (`t ≤ 0`), or goes more than twice as far (`t > 2 d₁`),
/// gives the newest alone, `[1, 0, 0]`.
pub(super) fn weights<const D: usize>(
    count: usize,
    len: usize,
    point: impl Fn(usize, usize) -> [f64; D],
) -> [f64; 3] {
    let last = [1.0, 0.0, 0.0];
    if count < 2 {
        return last;
    }
    // One pass over the coordinates: `|d₁|²`, the projection's numerator and `|d₂|²`.
    let (mut d1_sq, mut along, mut d2_sq) = (0.0, 0.0, 0.0);
    for k in 0..len {
        let (x, p, q) = (point(k, 0), point(k, 1), point(k, 2));
        d1_sq += (0..D).fold(0.0, |s, d| s + (p[d] - q[d]).powi(2));
        along += (0..D).fold(0.0, |s, d| s + (x[d] - p[d]) * (p[d] - q[d]));
        if count >= 3 {
            let r = point(k, 3);
            d2_sq += (0..D).fold(0.0, |s, d| s + (q[d] - r[d]).powi(2));
        }
    }
    let d1: f64 = d1_sq.sqrt();
    let t = along / d1;
    if !(t > 0.0 && t <= 2.0 * d1) {
        return last;
    }
    let linear = [(t + d1) / d1, -t / d1, 0.0];
    if count < 3 {
        return linear;
    }
    let d2: f64 = d2_sq.sqrt();
    if !(d2 >= 0.5 * d1 && d2 <= 2.0 * d1) {
        return linear;
    }
    let (x1, x2) = (-d1, -d1 - d2);
    [
        (t - x1) * (t - x2) / (x1 * x2),
        t * (t - x2) / (x1 * (x1 - x2)),
        t * (t - x1) / (x2 * (x2 - x1)),
    ]
}
