//! The options of a workspace grid (`cdpr workspace`, `Robot.workspace`): criterion, cable
//! model, method, margin and wrench set, checked together.

use super::{opt, Arg, RequestError};
use crate::cable::CableModel;
use crate::tension::{TensionMethod, TensionSettings};
use crate::workspace::{
    CableChoice, Criterion, Method, SaggingCables, WfwMargin, WorkspaceSettings, WrenchSet,
};

/// `criterion`, before its wrench set is known.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CriterionKind {
    /// Wrench-closure workspace.
    Wcw,
    /// Wrench-feasible workspace.
    Wfw,
}

fn unknown(option: super::Opt, s: &str, expected: &str) -> RequestError {
    RequestError::new(option, format!("unknown value `{s}` (expected {expected})"))
}

/// `criterion`: `wcw` or `wfw`.
pub fn criterion_name(s: &str) -> Result<CriterionKind, RequestError> {
    match s {
        "wcw" => Ok(CriterionKind::Wcw),
        "wfw" => Ok(CriterionKind::Wfw),
        _ => Err(unknown(opt::CRITERION, s, "wcw or wfw")),
    }
}

/// `cable` of a workspace: `straight` (`None`), `catenary` or `elastic-catenary`.
pub fn workspace_cable_name(s: &str) -> Result<Option<CableModel>, RequestError> {
    match s {
        "straight" => Ok(None),
        "catenary" => Ok(Some(CableModel::Catenary)),
        "elastic-catenary" => Ok(Some(CableModel::ElasticCatenary)),
        _ => Err(RequestError::new(
            opt::CABLE,
            format!("unknown cable model `{s}` (expected straight, catenary or elastic-catenary)"),
        )),
    }
}

/// `tension` of a workspace with sagging cables: `dsa` or `qpa`.
pub fn workspace_tension_name(s: &str) -> Result<TensionMethod, RequestError> {
    match s {
        "dsa" => Ok(TensionMethod::Dsa),
        "qpa" => Ok(TensionMethod::Qpa),
        _ => Err(unknown(opt::TENSION, s, "dsa or qpa")),
    }
}

/// `method`: `hyperplane` or `lp`.
pub fn method_name(s: &str) -> Result<Method, RequestError> {
    match s {
        "hyperplane" => Ok(Method::HyperplaneShifting),
        "lp" => Ok(Method::LinearProgram),
        _ => Err(unknown(opt::METHOD, s, "hyperplane or lp")),
    }
}

/// `margin`: `capacity` or `tension-distance`.
pub fn margin_name(s: &str) -> Result<WfwMargin, RequestError> {
    match s {
        "capacity" => Ok(WfwMargin::Capacity),
        "tension-distance" => Ok(WfwMargin::TensionDistance),
        _ => Err(unknown(opt::MARGIN, s, "capacity or tension-distance")),
    }
}

/// The options of a workspace grid, names already parsed.
#[derive(Debug, Clone, Copy)]
pub struct WorkspaceOptions<'a> {
    /// WCW or WFW.
    pub criterion: CriterionKind,
    /// `None`: straight cables; a heavy model: WFW through the coupled sag IK.
    pub cable: Option<CableModel>,
    /// Tension method of the coupled sag IK (sagging cables only; default QPA).
    pub tension: Option<TensionMethod>,
    /// Hyperplane shifting or linear programs.
    pub method: Method,
    /// WFW margin (default: capacity with hyperplane, tension distance with LP).
    pub margin: Option<WfwMargin>,
    /// A point mass at the platform origin, kg (WFW).
    pub payload_kg: f64,
    /// Extra wrench at the platform origin, N and N·m (WFW).
    pub wrench: Option<Arg<'a>>,
    /// Half-widths of a box of wrenches around it, ≥ 0 (WFW).
    pub wrench_box: Option<Arg<'a>>,
}

impl WorkspaceOptions<'_> {
    /// The settings, or why the options do not go together.
    pub fn settings(&self) -> Result<WorkspaceSettings, RequestError> {
        let cable = match self.cable {
            None => {
                if self.tension.is_some() {
                    return Err(RequestError::about(opt::TENSION)
                        .opt(opt::TENSION)
                        .text(" applies to sagging cables (")
                        .opt_value(opt::CABLE, "catenary|elastic-catenary")
                        .text(") only"));
                }
                CableChoice::Straight
            }
            Some(model) => {
                if self.criterion == CriterionKind::Wcw {
                    return Err(RequestError::about(opt::CABLE)
                        .opt(opt::CABLE)
                        .text(": sagging cables apply to ")
                        .opt_value(opt::CRITERION, "wfw")
                        .text(" only (WCW allows unbounded tensions, under which sagging cables become straight)"));
                }
                if self.margin.is_some() {
                    return Err(RequestError::new(
                        opt::MARGIN,
                        "with sagging cables the margin is the coupled solution's tension slack",
                    ));
                }
                CableChoice::Sagging(SaggingCables {
                    model,
                    tension: TensionSettings {
                        method: self.tension.unwrap_or(TensionMethod::Qpa),
                        ..TensionSettings::default()
                    },
                    ..SaggingCables::default()
                })
            }
        };
        let wfw_margin = match (self.margin, self.method) {
            (Some(WfwMargin::Capacity), Method::LinearProgram) => {
                return Err(RequestError::about(opt::MARGIN)
                    .opt_value(opt::MARGIN, "capacity")
                    .text(" needs ")
                    .opt_value(opt::METHOD, "hyperplane")
                    .text(" (the LP method computes the tension distance)"))
            }
            (Some(m), _) => m,
            (None, Method::HyperplaneShifting) => WfwMargin::Capacity,
            (None, Method::LinearProgram) => WfwMargin::TensionDistance,
        };
        let criterion = match self.criterion {
            CriterionKind::Wcw => {
                if self.wrench.is_some() || self.wrench_box.is_some() || self.payload_kg != 0.0 {
                    return Err(RequestError::about(opt::WRENCH)
                        .opt(opt::WRENCH)
                        .text(", ")
                        .opt(opt::WRENCH_BOX)
                        .text(" and ")
                        .opt(opt::PAYLOAD_KG)
                        .text(" apply to ")
                        .opt_value(opt::CRITERION, "wfw")
                        .text(" only"));
                }
                if self.margin.is_some() {
                    return Err(RequestError::about(opt::MARGIN)
                        .opt(opt::MARGIN)
                        .text(" applies to ")
                        .opt_value(opt::CRITERION, "wfw")
                        .text(" only"));
                }
                Criterion::Wcw
            }
            CriterionKind::Wfw => {
                let load = super::load(self.payload_kg, self.wrench)?;
                let half_widths = match self.wrench_box {
                    Some(b) => b.array::<6>(opt::WRENCH_BOX)?,
                    None => [0.0; 6],
                };
                if let Some(v) = half_widths.iter().find(|v| **v < 0.0) {
                    return Err(RequestError::new(
                        opt::WRENCH_BOX,
                        format!("half-widths must be ≥ 0, got {v}"),
                    ));
                }
                Criterion::Wfw(WrenchSet { load, half_widths })
            }
        };
        Ok(WorkspaceSettings {
            criterion,
            method: self.method,
            wfw_margin,
            cable,
            ..WorkspaceSettings::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::Frontend;
    use super::*;

    fn options() -> WorkspaceOptions<'static> {
        WorkspaceOptions {
            criterion: CriterionKind::Wfw,
            cable: None,
            tension: None,
            method: Method::HyperplaneShifting,
            margin: None,
            payload_kg: 0.0,
            wrench: None,
            wrench_box: None,
        }
    }

    #[test]
    fn defaults_and_margins() {
        let s = options().settings().unwrap();
        assert_eq!(s.wfw_margin, WfwMargin::Capacity);
        let s = WorkspaceOptions {
            method: Method::LinearProgram,
            ..options()
        }
        .settings()
        .unwrap();
        assert_eq!(s.wfw_margin, WfwMargin::TensionDistance);
        let s = WorkspaceOptions {
            cable: Some(CableModel::Catenary),
            tension: Some(TensionMethod::Dsa),
            ..options()
        }
        .settings()
        .unwrap();
        assert!(s.cable.is_sagging());
    }

    #[test]
    fn combinations_that_do_not_go_together() {
        let msg = |o: WorkspaceOptions<'_>, f| o.settings().unwrap_err().message(f);
        let o = WorkspaceOptions {
            tension: Some(TensionMethod::Dsa),
            ..options()
        };
        assert_eq!(
            msg(o, Frontend::Cli),
            "--tension applies to sagging cables (--cable catenary|elastic-catenary) only"
        );
        let o = WorkspaceOptions {
            criterion: CriterionKind::Wcw,
            payload_kg: 1.0,
            ..options()
        };
        assert_eq!(
            msg(o, Frontend::Python),
            "wrench=, wrench_box= and payload_kg= apply to criterion='wfw' only"
        );
        let o = WorkspaceOptions {
            margin: Some(WfwMargin::Capacity),
            method: Method::LinearProgram,
            ..options()
        };
        assert_eq!(
            msg(o, Frontend::Cli),
            "--margin capacity needs --method hyperplane (the LP method computes the tension distance)"
        );
        let o = WorkspaceOptions {
            wrench_box: Some(Arg::Numbers(&[1.0, 0.0, -2.0, 0.0, 0.0, 0.0])),
            ..options()
        };
        assert_eq!(
            msg(o, Frontend::Cli),
            "--wrench-box: half-widths must be ≥ 0, got -2"
        );
        assert_eq!(
            method_name("simplex")
                .unwrap_err()
                .message(Frontend::Python),
            "method=: unknown value `simplex` (expected hyperplane or lp)"
        );
    }
}
