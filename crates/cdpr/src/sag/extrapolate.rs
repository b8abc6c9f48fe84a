//! Extrapolating a solution along a trajectory from the last converged ones: the warm
//! starts of the coupled inverse kinematics (coordinates: the cables' end points) and of the
//! sagging forward kinematics (coordinates: the unstrained lengths).

/// The most stored solutions [`weights`] uses.
pub(super) const HISTORY: usize = 4;

/// Where a new point lies along the last step of a trajectory: from its coordinates `x`
/// and those of the newest two stored solutions `p₁`, `p₂` (one triple per coordinate),
/// `(t, d₁)` with `d₁ = |p₁ − p₂|` and `t = (x − p₁)·(p₁ − p₂)/d₁` the projection of the
/// new step on the last one.
pub(super) fn along<const D: usize>(
    coordinates: impl Iterator<Item = ([f64; D], [f64; D], [f64; D])>,
) -> (f64, f64) {
    let (mut d1_sq, mut dot) = (0.0, 0.0);
    for (x, p, q) in coordinates {
        for d in 0..D {
            let step = p[d] - q[d];
            d1_sq += step * step;
            dot += (x[d] - p[d]) * step;
        }
    }
    let d1 = f64::sqrt(d1_sq);
    (dot / d1, d1)
}

/// The distance between two stored solutions' coordinates.
pub(super) fn distance<const D: usize>(pairs: impl Iterator<Item = ([f64; D], [f64; D])>) -> f64 {
    let mut sq = 0.0;
    for (p, q) in pairs {
        for d in 0..D {
            sq += (p[d] - q[d]) * (p[d] - q[d]);
        }
    }
    f64::sqrt(sq)
}

/// Lagrange weights of the newest stored solutions (newest first) for a new point at `t`
/// along the trajectory ([`along`]), `steps` the distances between the stored ones, newest
/// first (`d₁ = |p₁ − p₂|`, `d₂ = |p₂ − p₃|`, …; one fewer than the solutions stored, at
/// most `HISTORY − 1` read). The stored solutions are placed at `0, −d₁, −d₁ − d₂, …`: the
/// line through the newest two, or the polynomial through the newest three or four
/// (quadratic, cubic) while each earlier step is within a factor 2 of `d₁` (an even pace).
/// The cubic's error is of the fourth order in the step: along the coupled IK's bench
/// trajectory (a step of ~1/150 of the path's radius) its start leaves Newton one step where
/// the quadratic's left two on a fifth of the poses. A new point that does not go on along
/// the trajectory (`t ≤ 0`), goes more than twice as far (`t > 2 d₁`), or no step (fewer
/// than two solutions) gives the newest alone, `[1, 0, 0, 0]`.
pub(super) fn weights(t: f64, steps: &[f64]) -> [f64; HISTORY] {
    let last = [1.0, 0.0, 0.0, 0.0];
    let Some(&d1) = steps.first() else {
        return last;
    };
    if !(t > 0.0 && t <= 2.0 * d1) {
        return last;
    }
    let mut nodes = [0.0; HISTORY];
    let mut used = 1;
    for &d in steps.iter().take(HISTORY - 1) {
        if !(d >= 0.5 * d1 && d <= 2.0 * d1) {
            break;
        }
        nodes[used] = nodes[used - 1] - d;
        used += 1;
    }
    let mut w = [0.0; HISTORY];
    for j in 0..used {
        w[j] = (0..used)
            .filter(|&i| i != j)
            .fold(1.0, |acc, i| acc * (t - nodes[i]) / (nodes[j] - nodes[i]));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::{along, distance, weights};

    /// The weights reproduce every polynomial of their degree exactly (the Lagrange
    /// property), sum to one, and fall back as documented.
    #[test]
    fn weights_are_the_lagrange_polynomials_of_the_steps() {
        let steps = [0.3, 0.35, 0.28];
        let t: f64 = 0.31;
        let nodes: [f64; 4] = [0.0, -0.3, -0.65, -0.93];
        for (count, degree) in [(2, 1), (3, 2), (4, 3)] {
            let w = weights(t, &steps[..count - 1]);
            assert!(w[count..].iter().all(|&x| x == 0.0));
            for power in 0..=degree {
                let fit: f64 = (0..count).map(|j| w[j] * nodes[j].powi(power)).sum();
                let exact = t.powi(power);
                assert!(
                    (fit - exact).abs() < 1e-13,
                    "{count} {power}: {fit} {exact}"
                );
            }
        }
        // An uneven pace stops at the last even step; no step, backwards or too far: the
        // newest alone.
        let w = weights(t, &[0.3, 0.35, 0.9]);
        assert!(w[3] == 0.0 && (w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert_eq!(weights(t, &[0.3, 0.1]), weights(t, &[0.3]));
        for (t, steps) in [(t, &[][..]), (-0.1, &[0.3][..]), (0.61, &[0.3][..])] {
            assert_eq!(weights(t, steps), [1.0, 0.0, 0.0, 0.0]);
        }
    }

    #[test]
    fn along_projects_on_the_last_step() {
        // p₂ → p₁ is a step of 5 along (3, 4); the new point goes 2 on along it and 1 across.
        let (p, q) = ([3.0, 4.0], [0.0, 0.0]);
        let x = [3.0 + 0.4 * 3.0 - 0.8, 4.0 + 0.4 * 4.0 + 0.6];
        let (t, d1) = along(std::iter::once((x, p, q)));
        assert!(
            (d1 - 5.0).abs() < 1e-15 && (t - 2.0).abs() < 1e-14,
            "{t} {d1}"
        );
        let d = distance([([1.0], [4.0]), ([2.0], [-2.0])].into_iter());
        assert!((d - 5.0).abs() < 1e-15);
    }
}
