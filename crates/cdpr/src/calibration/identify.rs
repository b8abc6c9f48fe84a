//! Identifiability: which parameter directions the measurements determine.
//!
//! The Jacobian `J` (residuals × parameters) is first *column-equilibrated*,
//! `J_n = J S`, `S = diag(1/‖J_k‖)` (a column with no effect at all keeps scale 1), so that
//! the metre-, log- and mixed-unit parameters compare; its SVD `J_n = U Σ Vᵀ` then gives the
//! rank (singular values above `tol · σ_max`), the condition number `σ_max / σ_min` of the
//! identifiable part, and the null space `N` (the right singular vectors below the
//! threshold). Directions in `N` change no residual: they are *fixed* — the solver moves
//! only in the span of the other singular vectors, so the estimate keeps the nominal
//! model's value along every unidentifiable direction — and *named*, by testing a
//! dictionary of physically meaningful directions for membership in `N` (its share inside
//! `N` ≥ 99 %): a single parameter (e.g. a density the cable model ignores), a common
//! translation or rotation of all anchors (the robot's frame against the measurement
//! frame), of all attachments (the platform frame against the tracked one), or of both
//! together, a cable's anchor and attachment moved together (a platform that never turns),
//! an anchor moved along its cable together with
//! its length offset, a cable's `EA` against its offset (a cable whose tension never
//! changes). Whatever part of `N` the dictionary does not explain is reported by its
//! largest components.

use nalgebra::{DMatrix, DVector, Vector3};
use serde::Serialize;

use super::params::{Layout, ParamKind};
use crate::cable::CableModel;
use crate::Robot;

/// A direction in parameter space the measurements do not determine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnidentifiableDirection {
    /// What it is, e.g. `common translation of all anchors along z`.
    pub description: String,
    /// The parameters it moves and their weights (unit vector in the equilibrated
    /// parameters), largest first.
    pub parameters: Vec<(String, f64)>,
}

/// The SVD analysis of one Jacobian.
#[derive(Debug, Clone)]
pub(super) struct Analysis {
    /// Column scales `s_k = ‖J_k‖` (1 for a zero column).
    pub scale: DVector<f64>,
    /// Orthonormal basis (columns) of the identifiable subspace, equilibrated coordinates.
    pub range: DMatrix<f64>,
    /// Orthonormal basis of the null space.
    pub null: DMatrix<f64>,
    /// Number of singular values above the threshold.
    pub rank: usize,
    /// `σ_max / σ_min` over the identifiable part.
    pub condition: f64,
}

/// Analyses `jac` with relative threshold `tol`. Only the `active` columns are analysed
/// (the others are held fixed: no identifiable direction moves them). A column whose
/// typical change (`typical[k]`: 1 cm, or 10 % for the log parameters) moves the residuals
/// by less than a nanometre in all counts as no effect at all, however the other columns
/// scale: such a parameter (a density the model ignores, the stiffness of a cable that is
/// slack at every pose) is unidentifiable, and its column is not equilibrated into
/// prominence.
pub(super) fn analyse(jac: &DMatrix<f64>, tol: f64, active: &[bool], typical: &[f64]) -> Analysis {
    let np = jac.ncols();
    let live: Vec<bool> = (0..np)
        .map(|k| {
            let n = jac.column(k).norm();
            active[k] && n.is_finite() && n * typical[k] >= 1e-9
        })
        .collect();
    let scale = DVector::from_iterator(
        np,
        (0..np).map(|k| if live[k] { jac.column(k).norm() } else { 1.0 }),
    );
    let mut jn = jac.clone();
    for (k, mut c) in jn.column_iter_mut().enumerate() {
        if live[k] {
            c /= scale[k];
        } else {
            c.fill(0.0);
        }
    }
    // Right singular vectors of J_n from the eigen-decomposition-free route: SVD of J_n
    // (rows ≥ columns in any useful problem; with fewer rows the missing ones are null).
    let svd = jn.svd(false, true);
    let vt = svd.v_t.expect("v_t requested");
    let mut pairs: Vec<(f64, usize)> = svd
        .singular_values
        .iter()
        .enumerate()
        .map(|(i, s)| (*s, i))
        .collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let smax = pairs.first().map_or(0.0, |p| p.0);
    let thresh = tol * smax;
    let mut range_cols = Vec::new();
    let mut null_cols = Vec::new();
    for &(s, i) in &pairs {
        let v = vt.row(i).transpose();
        if s > thresh && smax > 0.0 {
            range_cols.push(v);
        } else {
            null_cols.push(v);
        }
    }
    // Fewer residuals than parameters: complete the null space.
    if vt.nrows() < np {
        let mut basis: Vec<DVector<f64>> = range_cols.iter().chain(&null_cols).cloned().collect();
        for k in 0..np {
            let mut e = DVector::zeros(np);
            e[k] = 1.0;
            for b in &basis {
                let d = b.dot(&e);
                e -= b * d;
            }
            let nrm = e.norm();
            if nrm > 1e-8 {
                e /= nrm;
                basis.push(e.clone());
                null_cols.push(e);
            }
            if basis.len() == np {
                break;
            }
        }
    }
    // A column without effect (or held fixed) stays exactly where it is: the identifiable
    // directions have no component along it. Held columns are not part of the null space.
    for k in (0..np).filter(|&k| !live[k]) {
        for v in range_cols.iter_mut() {
            v[k] = 0.0;
        }
    }
    let mut kept: Vec<DVector<f64>> = Vec::new();
    for mut v in null_cols {
        for k in (0..np).filter(|&k| !active[k]) {
            v[k] = 0.0;
        }
        for b in &kept {
            let d = b.dot(&v);
            v -= b * d;
        }
        let nv = v.norm();
        if nv > 1e-6 {
            kept.push(v / nv);
        }
    }
    let null_cols = kept;
    let rank = range_cols.len();
    let smin = pairs.get(rank.saturating_sub(1)).map_or(0.0, |p| p.0);
    let to_matrix = |cols: &[DVector<f64>]| {
        if cols.is_empty() {
            DMatrix::zeros(np, 0)
        } else {
            DMatrix::from_columns(cols)
        }
    };
    Analysis {
        scale,
        range: to_matrix(&range_cols),
        null: to_matrix(&null_cols),
        rank,
        condition: if smin > 0.0 {
            smax / smin
        } else {
            f64::INFINITY
        },
    }
}

/// A named candidate direction in `θ` coordinates.
struct Candidate {
    description: String,
    theta: DVector<f64>,
}

/// Names the null space of `a` (see the module docs). `tension_n[i]` is cable `i`'s mean
/// tension over the measurements and `length_m[i]` its mean commanded length (for the
/// `EA` ↔ offset direction); `cable_dir[i]` its mean unit direction platform → anchor.
pub(super) fn name_null_space(
    a: &Analysis,
    robot: &Robot,
    layout: &Layout,
    per_cable: &[(Vector3<f64>, f64, f64)],
    model: CableModel,
) -> Vec<UnidentifiableDirection> {
    if a.null.ncols() == 0 {
        return Vec::new();
    }
    let np = layout.len();
    let to_eq = |theta: &DVector<f64>| -> DVector<f64> {
        DVector::from_iterator(np, (0..np).map(|k| theta[k] * a.scale[k]))
    };
    let mut found: Vec<(UnidentifiableDirection, DVector<f64>)> = Vec::new();
    for cand in candidates(robot, layout, per_cable, model) {
        let d = to_eq(&cand.theta);
        let nd = d.norm();
        if nd == 0.0 {
            continue;
        }
        let d = d / nd;
        let inside = (a.null.transpose() * &d).norm();
        if inside < 0.99 {
            continue;
        }
        // Skip it if the directions already named explain it.
        let mut rest = d.clone();
        for (_, prev) in &found {
            let c = prev.dot(&rest);
            rest -= prev * c;
        }
        if rest.norm() < 0.1 {
            continue;
        }
        let rest_n = rest.clone() / rest.norm();
        found.push((
            UnidentifiableDirection {
                description: cand.description,
                parameters: components(layout, &d),
            },
            rest_n,
        ));
        if found.len() == a.null.ncols() {
            break;
        }
    }
    // What the dictionary does not explain: the null space minus the named directions.
    let mut leftover: Vec<DVector<f64>> = Vec::new();
    for k in 0..a.null.ncols() {
        let mut v = a.null.column(k).into_owned();
        for (_, prev) in &found {
            let c = prev.dot(&v);
            v -= prev * c;
        }
        for prev in &leftover {
            let c = prev.dot(&v);
            v -= prev * c;
        }
        let nv = v.norm();
        if nv > 1e-6 {
            leftover.push(v / nv);
        }
    }
    let mut out: Vec<UnidentifiableDirection> = found.into_iter().map(|(d, _)| d).collect();
    for v in leftover {
        out.push(UnidentifiableDirection {
            description: "a combination of parameters (largest components listed)".into(),
            parameters: components(layout, &v),
        });
    }
    out
}

/// The largest components of an equilibrated unit vector (at most 6, above 5 %).
fn components(layout: &Layout, v: &DVector<f64>) -> Vec<(String, f64)> {
    let mut c: Vec<(usize, f64)> = v.iter().copied().enumerate().collect();
    c.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    c.into_iter()
        .filter(|(_, w)| w.abs() >= 0.05)
        .take(6)
        .map(|(k, w)| (layout.params[k].name(), (w * 1e4).round() / 1e4))
        .collect()
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn candidates(
    robot: &Robot,
    layout: &Layout,
    per_cable: &[(Vector3<f64>, f64, f64)],
    model: CableModel,
) -> Vec<Candidate> {
    let np = layout.len();
    let find = |cable: usize, kind: ParamKind| {
        layout
            .by_cable
            .get(cable)?
            .iter()
            .copied()
            .find(|&p| layout.params[p].kind == kind)
    };
    let mut out = Vec::new();
    // Single parameters.
    for (k, p) in layout.params.iter().enumerate() {
        let mut t = DVector::zeros(np);
        t[k] = 1.0;
        let blind = match p.kind {
            ParamKind::AxialStiffness => !model.is_elastic(),
            ParamKind::LinearDensity => !model.is_heavy(),
            _ => false,
        };
        let description = if blind {
            format!(
                "{} (the {} cable model does not use it)",
                p.name(),
                model.name()
            )
        } else {
            format!("{} alone", p.name())
        };
        out.push(Candidate {
            description,
            theta: t,
        });
    }
    let cables: Vec<usize> = (0..robot.cable_count())
        .filter(|&i| !layout.by_cable[i].is_empty())
        .collect();
    // A cable's anchor and attachment moved together: no change of its chord while the
    // platform keeps its orientation (the translational patterns), so the finer naming
    // comes before the common translations it adds up to.
    for &i in &cables {
        for (ax, name) in AXES.iter().enumerate() {
            if let (Some(a), Some(b)) = (
                find(i, ParamKind::Anchor(ax)),
                find(i, ParamKind::Attachment(ax)),
            ) {
                let mut t = DVector::zeros(np);
                t[a] = 1.0;
                t[b] = 1.0;
                out.push(Candidate {
                    description: format!(
                        "cable {i}: anchor and attachment moved together along {name}"
                    ),
                    theta: t,
                });
            }
        }
    }
    // Rigid motions of a group of points (anchors in B, attachments in E).
    let rigid = |kind: fn(usize) -> ParamKind,
                 point: &dyn Fn(usize) -> Vector3<f64>,
                 delta: &dyn Fn(Vector3<f64>) -> Vector3<f64>|
     -> Option<DVector<f64>> {
        let mut t = DVector::zeros(np);
        for &i in &cables {
            let d = delta(point(i));
            for a in 0..3 {
                t[find(i, kind(a))?] = d[a];
            }
        }
        Some(t)
    };
    let centroid = |point: &dyn Fn(usize) -> Vector3<f64>| {
        cables.iter().map(|&i| point(i)).sum::<Vector3<f64>>() / cables.len().max(1) as f64
    };
    let anchor = |i: usize| robot.cables()[i].anchor_m;
    let attach = |i: usize| robot.cables()[i].attachment_m;
    let (ca, cb) = (centroid(&anchor), centroid(&attach));
    for (ax, axis) in AXES.iter().enumerate() {
        let e = Vector3::ith(ax, 1.0);
        let shift = |_: Vector3<f64>| e;
        let both = rigid(ParamKind::Anchor, &anchor, &shift)
            .zip(rigid(ParamKind::Attachment, &attach, &shift))
            .map(|(a, b)| a + b);
        if let Some(t) = both {
            out.push(Candidate {
                description: format!(
                    "common translation of all anchors and attachments along {axis}"
                ),
                theta: t,
            });
        }
        for (kind, what, point, c) in [
            (
                ParamKind::Anchor as fn(usize) -> ParamKind,
                "anchors",
                &anchor as &dyn Fn(usize) -> Vector3<f64>,
                ca,
            ),
            (ParamKind::Attachment, "attachments", &attach, cb),
        ] {
            if let Some(t) = rigid(kind, point, &shift) {
                out.push(Candidate {
                    description: format!("common translation of all {what} along {axis}"),
                    theta: t,
                });
            }
            if let Some(t) = rigid(kind, point, &|p| e.cross(&(p - c))) {
                out.push(Candidate {
                    description: format!(
                        "common rotation of all {what} about their centroid's {axis} axis"
                    ),
                    theta: t,
                });
            }
        }
    }
    // Per cable couplings.
    for &i in &cables {
        let (u, tension, length) = per_cable[i];
        let off = find(i, ParamKind::LengthOffset);
        if let (Some(o), Some(ax)) = (off, find(i, ParamKind::Anchor(0))) {
            let mut t = DVector::zeros(np);
            for a in 0..3 {
                t[ax + a] = u[a];
            }
            t[o] = 1.0;
            out.push(Candidate {
                description: format!(
                    "cable {i}: anchor moved along the cable with its length offset"
                ),
                theta: t,
            });
        }
        if let (Some(o), Some(ea)) = (off, find(i, ParamKind::AxialStiffness)) {
            // δθ = 1 doubles the compliance: the stretch grows by τ L0 / EA; a shorter
            // offset of the same size compensates it when τ does not change.
            let ea_n = layout.params[ea].nominal;
            let mut t = DVector::zeros(np);
            t[ea] = 1.0;
            t[o] = -tension * length / ea_n;
            if t[o].is_finite() {
                out.push(Candidate {
                    description: format!(
                        "cable {i}: axial stiffness against its length offset (its tension hardly varies)"
                    ),
                    theta: t,
                });
            }
        }
    }
    out
}
