//! One row of `cdpr sag`: what it holds, how a cable solution becomes one, and its JSON
//! (hand-written for the batch hot path, the bytes serde_json writes), CSV and table text.

use serde::Serialize;

use cdpr::cable::{CableModel, CableSolution, CableSolver, CableStatus, ZERO_TENSION_REASON};
use cdpr::pipeline::CableReport;

use crate::output::{num, write_num, Report};

/// One cable's result: inputs, status, `H_n`, `V_n`, the SPEC §1 keys, the solver's
/// iterations, and which root it is (`branch`, `other_branch_exists`). A row whose status is
/// not `ok` carries no numbers but its inputs `horizontal_m` and `vertical_m`: every other
/// number is NaN (JSON `null`, an empty CSV field), `branch` and `other_branch_exists` are
/// `null`.
#[derive(Debug, Serialize)]
pub struct SagReport {
    pub(super) status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) message: Option<String>,
    pub(super) model: &'static str,
    pub(super) horizontal_m: f64,
    pub(super) vertical_m: f64,
    #[serde(rename = "H_n")]
    pub(super) h_n: f64,
    #[serde(rename = "V_n")]
    pub(super) v_n: f64,
    pub(super) chord_m: f64,
    pub(super) length_m: f64,
    pub(super) arc_length_m: f64,
    pub(super) sag_correction_m: f64,
    pub(super) elongation_m: f64,
    pub(super) max_deflection_m: f64,
    pub(super) tension_n: f64,
    pub(super) tension_anchor_n: f64,
    pub(super) iterations: usize,
    /// `taut` or `slack`: the side of the tension minimum the returned cable is on.
    pub(super) branch: Option<&'static str>,
    /// Whether a cable of the other branch has the same end point and tension.
    pub(super) other_branch_exists: Option<bool>,
}

/// What a row asked for: the given tension (`None`: a given length) and whether the slack
/// branch (for the messages of rows without a root).
#[derive(Debug, Clone, Copy)]
pub(super) struct Asked {
    pub(super) tension_n: Option<f64>,
    pub(super) slack: bool,
}

/// Why a solve did not give an `ok` row.
fn failure_message(solver: &CableSolver, s: &CableSolution, asked: Asked) -> String {
    let model = solver.model.name();
    if s.status == CableStatus::Infeasible && asked.tension_n == Some(0.0) {
        return format!("{model} model: {ZERO_TENSION_REASON}");
    }
    if s.status == CableStatus::Infeasible && asked.slack && !solver.model.is_heavy() {
        return format!("{model} model: infeasible (a massless cable has no slack branch)");
    }
    format!("{model} model: {}", s.status.name())
}

impl SagReport {
    /// The row of solution `s` of `solver` for the end point `(x, z)`, solved for `asked`.
    pub(super) fn from_solution(
        solver: &CableSolver,
        x: f64,
        z: f64,
        s: &CableSolution,
        asked: Asked,
    ) -> SagReport {
        let model = solver.model;
        let info = solver.branch_info(s);
        let Some(info) = info.filter(|_| s.status.is_converged()) else {
            let mut r = SagReport::error(model, failure_message(solver, s, asked));
            r.status = match s.status {
                // Converged but without a finite branch (non-finite derivatives): not a
                // solution a user should take.
                CableStatus::Converged => CableStatus::NotProgressing.name(),
                other => other.name(),
            };
            r.horizontal_m = x;
            r.vertical_m = z;
            r.iterations = s.iterations;
            return r;
        };
        SagReport {
            status: "ok",
            message: None,
            model: model.name(),
            horizontal_m: x,
            vertical_m: z,
            h_n: s.h_n,
            v_n: s.v_n,
            chord_m: s.chord_m,
            length_m: s.length_m,
            arc_length_m: s.arc_length_m,
            sag_correction_m: s.sag_correction_m,
            elongation_m: s.elongation_m,
            max_deflection_m: s.max_deflection_m,
            tension_n: s.tension_n,
            tension_anchor_n: s.tension_anchor_n,
            iterations: s.iterations,
            branch: Some(info.branch.name()),
            other_branch_exists: Some(info.other_exists),
        }
    }

    /// A row that could not be solved (bad row, or no root): NaN numbers.
    pub(super) fn error(model: CableModel, message: String) -> SagReport {
        let nan = f64::NAN;
        SagReport {
            status: "error",
            message: Some(message),
            model: model.name(),
            horizontal_m: nan,
            vertical_m: nan,
            h_n: nan,
            v_n: nan,
            chord_m: nan,
            length_m: nan,
            arc_length_m: nan,
            sag_correction_m: nan,
            elongation_m: nan,
            max_deflection_m: nan,
            tension_n: nan,
            tension_anchor_n: nan,
            iterations: 0,
            branch: None,
            other_branch_exists: None,
        }
    }

    /// The numbers after `vertical_m`: `H_n`, `V_n`, then [`CableReport::FIELDS`].
    fn solved(&self) -> [f64; 10] {
        [
            self.h_n,
            self.v_n,
            self.chord_m,
            self.length_m,
            self.arc_length_m,
            self.sag_correction_m,
            self.elongation_m,
            self.max_deflection_m,
            self.tension_n,
            self.tension_anchor_n,
        ]
    }

    /// Appends the compact JSON of this row to `buf`: the bytes `serde_json::to_string`
    /// gives (same keys, order and number formatting), without a `String` per row.
    pub(super) fn write_json(&self, buf: &mut Vec<u8>) {
        use crate::json::{keyed_f64s, str as str_json, usize as int_json};
        buf.extend_from_slice(b"{\"status\":");
        str_json(buf, self.status);
        if let Some(m) = &self.message {
            buf.extend_from_slice(b",\"message\":");
            str_json(buf, m);
        }
        buf.extend_from_slice(b",\"model\":");
        str_json(buf, self.model);
        keyed_f64s(
            buf,
            [b",\"horizontal_m\":", b",\"vertical_m\":"],
            [self.horizontal_m, self.vertical_m],
        );
        let [h, v, cable @ ..] = self.solved();
        keyed_f64s(buf, [b",\"H_n\":", b",\"V_n\":"], [h, v]);
        keyed_f64s(buf, crate::json::CABLE_KEYS, cable);
        buf.extend_from_slice(b",\"iterations\":");
        int_json(buf, self.iterations);
        buf.extend_from_slice(b",\"branch\":");
        match self.branch {
            Some(b) => str_json(buf, b),
            None => buf.extend_from_slice(b"null"),
        }
        buf.extend_from_slice(match self.other_branch_exists {
            Some(true) => b",\"other_branch_exists\":true}",
            Some(false) => b",\"other_branch_exists\":false}",
            None => b",\"other_branch_exists\":null}",
        });
    }
}

impl SagReport {
    /// Appends this row's CSV line (the header first for row 0): the text of
    /// [`Report::csv_header`] and [`Report::csv_rows`], without a `String` per field.
    pub(super) fn write_csv(&self, row: usize, buf: &mut Vec<u8>) {
        if row == 0 {
            buf.extend_from_slice(self.csv_header().join(",").as_bytes());
            buf.push(b'\n');
        }
        buf.extend_from_slice(itoa::Buffer::new().format(row).as_bytes());
        for text in [self.status, self.model] {
            buf.push(b',');
            buf.extend_from_slice(text.as_bytes());
        }
        let numbers = [self.horizontal_m, self.vertical_m];
        for v in numbers.into_iter().chain(self.solved()) {
            buf.push(b',');
            write_num(buf, v);
        }
        buf.push(b',');
        buf.extend_from_slice(itoa::Buffer::new().format(self.iterations).as_bytes());
        buf.push(b',');
        buf.extend_from_slice(self.branch.unwrap_or("").as_bytes());
        buf.extend_from_slice(match self.other_branch_exists {
            Some(true) => b",true,",
            Some(false) => b",false,",
            None => b",,",
        });
        if let Some(m) = &self.message {
            buf.extend_from_slice(m.replace(',', ";").as_bytes());
        }
        buf.push(b'\n');
    }
}

impl Report for SagReport {
    fn csv_header(&self) -> Vec<String> {
        let head = [
            "row",
            "status",
            "model",
            "horizontal_m",
            "vertical_m",
            "H_n",
            "V_n",
        ];
        head.into_iter()
            .chain(CableReport::FIELDS)
            .chain(["iterations", "branch", "other_branch_exists", "message"])
            .map(String::from)
            .collect()
    }

    fn csv_rows(&self, row: usize) -> Vec<Vec<String>> {
        let mut v = vec![
            row.to_string(),
            self.status.to_string(),
            self.model.to_string(),
            num(self.horizontal_m),
            num(self.vertical_m),
        ];
        v.extend(self.solved().map(num));
        v.push(self.iterations.to_string());
        v.push(self.branch.unwrap_or("").to_string());
        v.push(
            self.other_branch_exists
                .map_or(String::new(), |b| b.to_string()),
        );
        v.push(self.message.as_deref().unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        let mut s = format!(
            "status {}  model {}  iterations {}\n",
            self.status, self.model, self.iterations
        );
        if let Some(m) = &self.message {
            s.push_str(&format!("  {m}\n"));
        }
        if let (Some(b), Some(other)) = (self.branch, self.other_branch_exists) {
            let other = if other {
                "the other branch has a root too"
            } else {
                "no other root"
            };
            s.push_str(&format!("  branch {b} ({other})\n"));
        }
        let rows = ["H_n", "V_n"].into_iter().chain(CableReport::FIELDS);
        for (k, v) in rows.zip(self.solved()) {
            s.push_str(&format!("  {k:<18} {v:.12}\n"));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cdpr::cable::{CableParams, CatenaryBranch};

    #[test]
    fn write_json_and_csv_match_the_generic_writers() {
        let p = CableParams::steel(0.005, 9.81);
        let mut reports = vec![SagReport::error(
            CableModel::Catenary,
            "f.csv: line 2: column `x`: \"a\" is not a number".into(),
        )];
        for model in CableModel::ALL {
            let s = CableSolver::new(model, p);
            for (x, z, t) in [(4.0, -2.0, 150.0), (0.0, -3.0, 80.0), (30.0, 1.0, 0.5)] {
                for b in CatenaryBranch::ALL {
                    let sol = s.solve_tension_branch(x, z, t, b);
                    let asked = Asked {
                        tension_n: Some(t),
                        slack: b == CatenaryBranch::Slack,
                    };
                    reports.push(SagReport::from_solution(&s, x, z, &sol, asked));
                }
            }
            let length = Asked {
                tension_n: None,
                slack: false,
            };
            let sol = s.solve_length(4.0, -2.0, 4.6);
            reports.push(SagReport::from_solution(&s, 4.0, -2.0, &sol, length));
            let zero = Asked {
                tension_n: Some(0.0),
                slack: false,
            };
            let sol = s.solve_tension(4.0, -2.0, 0.0);
            reports.push(SagReport::from_solution(&s, 4.0, -2.0, &sol, zero));
        }
        assert!(reports.iter().any(|r| r.branch == Some("slack")));
        assert!(reports.iter().any(|r| r.status == "infeasible"));
        for (row, r) in reports.iter().enumerate() {
            let mut b = Vec::new();
            r.write_json(&mut b);
            assert_eq!(
                String::from_utf8(b).unwrap(),
                serde_json::to_string(r).unwrap()
            );
            let mut b = Vec::new();
            r.write_csv(row, &mut b);
            let text = crate::output::render(crate::args::Format::Csv, false, r, row).unwrap();
            assert_eq!(String::from_utf8(b).unwrap(), text);
        }
    }
}
