//! `cdpr experiment NAME|all --out DIR`: reproduces the thesis scenarios (SPEC §5) as CSV,
//! pictures (PNG and SVG) and a report (`report.md`, `report.html` with the pictures inline
//! and, for `large16-circle`, the 3D view of `cdpr view`).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use cdpr::cable::CableModel;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::Coupling;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr_experiments::{circle_poses, run, Column, Models, Scenario, Section, Table};
use cdpr_view::{SceneLabels, SceneSettings};

use crate::error::{usage, CliError};
use crate::output::num;

/// Arguments of `cdpr experiment`.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// A scenario (fig4-21, fig4-27, large16-circle, table4-8, accuracy, workspace,
    /// sensitivity, pulleys, stiffness, calibration) or `all`.
    pub name: String,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Folder of the shipped surrogate models (icspa.json, cspa-tho8-dsa.json,
    /// cspa-tho8-qpa.json); default `models/` of the current directory, else of the source tree.
    #[arg(long)]
    pub models: Option<PathBuf>,
}

fn io_err(p: &Path, e: std::io::Error) -> CliError {
    usage(format!("{}: {e}", p.display()))
}

fn write_csv(t: &Table, dir: &Path) -> Result<(), CliError> {
    let path = dir.join(format!("{}.csv", t.name));
    let mut s = t
        .columns
        .iter()
        .map(Column::name)
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for r in 0..t.rows() {
        let row: Vec<String> = t
            .columns
            .iter()
            .map(|c| match c {
                Column::Num(_, v) => num(v[r]),
                Column::Text(_, v) => v[r].replace(',', ";"),
            })
            .collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    std::fs::write(&path, s).map_err(|e| io_err(&path, e))
}

/// Minimal Markdown → HTML for the report text: paragraphs, `- ` lists, `|` tables, `code`.
fn markdown_to_html(md: &str) -> String {
    let esc = |s: &str| {
        let s = s
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let mut out = String::new();
        for (k, part) in s.split('`').enumerate() {
            if k % 2 == 1 {
                out.push_str(&format!("<code>{part}</code>"));
            } else {
                out.push_str(part);
            }
        }
        out
    };
    let mut html = String::new();
    for block in md.split("\n\n") {
        let lines: Vec<&str> = block.lines().filter(|l| !l.trim().is_empty()).collect();
        if lines.is_empty() {
            continue;
        }
        if lines.iter().all(|l| l.trim_start().starts_with("- ")) {
            html.push_str("<ul>\n");
            for l in lines {
                html.push_str(&format!(
                    "<li>{}</li>\n",
                    esc(l.trim_start().trim_start_matches("- "))
                ));
            }
            html.push_str("</ul>\n");
        } else if lines.iter().all(|l| l.trim_start().starts_with('|')) {
            html.push_str("<table>\n");
            for (k, l) in lines.iter().enumerate() {
                if l.contains("---") {
                    continue;
                }
                let tag = if k == 0 { "th" } else { "td" };
                let cells: Vec<String> = l
                    .trim()
                    .trim_matches('|')
                    .split('|')
                    .map(|c| format!("<{tag}>{}</{tag}>", esc(c.trim())))
                    .collect();
                html.push_str(&format!("<tr>{}</tr>\n", cells.concat()));
            }
            html.push_str("</table>\n");
        } else {
            html.push_str(&format!("<p>{}</p>\n", esc(&lines.join(" "))));
        }
    }
    html
}

/// Height of an embedded 3D view in the report, CSS pixels.
const VIEW_HEIGHT_PX: u32 = 620;

/// The 3D view of the large16 circle, with the section's own pipeline (QPA, `τ_ref = τ_min`,
/// inextensible catenary, decoupled), as a standalone page.
fn large16_view() -> Result<String, CliError> {
    let spec = cdpr_experiments::LARGE16;
    let robot = cdpr::model::load_robot(spec.robot)?;
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        cable: CableModel::Catenary,
        coupling: Coupling::Decoupled,
        ..PipelineSettings::default()
    };
    let nodes = super::view::ik_nodes(&robot, &circle_poses(&spec), settings);
    let labels = SceneLabels {
        title: format!(
            "large16 — Ø {} m circle at ({}, {}, {}) tilted {}°, {} nodes",
            2.0 * spec.radius_m,
            spec.center_m[0],
            spec.center_m[1],
            spec.center_m[2],
            spec.tilt_x_deg,
            spec.nodes
        ),
        tension_method: TensionMethod::Qpa.name().to_string(),
        coupling: Coupling::Decoupled.name().to_string(),
        source: "cdpr experiment large16-circle".to_string(),
    };
    let (page, _) = super::view::page(
        &robot,
        CableModel::Catenary,
        &nodes,
        labels,
        SceneSettings::default(),
    )?;
    Ok(page)
}

/// `views`: `(section name, file name, page)` of the 3D views to embed after a section's text.
fn write_report(
    sections: &[Section],
    views: &[(String, String, String)],
    dir: &Path,
    seconds: f64,
) -> Result<(), CliError> {
    let mut md = String::from("# cdpr — thesis scenarios reproduced\n\n");
    md.push_str(&format!(
        "Generated by `cdpr experiment` in {seconds:.1} s. Every number below is measured by this run; \
         the CSV files next to this report hold one row per trajectory node.\n\n"
    ));
    let mut html = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>cdpr — thesis scenarios</title>\n\
         <style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em}\
         table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\
         code{background:#f3f3f3}figure{margin:1em 0}svg{max-width:100%;height:auto}</style></head><body>\n\
         <h1>cdpr — thesis scenarios reproduced</h1>\n",
    );
    html.push_str(&format!(
        "<p>Generated by <code>cdpr experiment</code> in {seconds:.1} s.</p>\n"
    ));
    for s in sections {
        md.push_str(&format!("## {}\n\n{}\n", s.title, s.text));
        html.push_str(&format!(
            "<h2>{}</h2>\n{}",
            s.title,
            markdown_to_html(&s.text)
        ));
        for (_, file, page) in views.iter().filter(|(name, _, _)| *name == s.name) {
            md.push_str(&format!(
                "3D view (orbit, sag exaggeration, tension colours, play along the path): \
                 [`{file}`]({file})\n\n"
            ));
            html.push_str(&format!(
                "<p>3D view: drag to orbit, wheel to zoom, hover a cable for its length, sag and \
                 tensions; the sag is drawn exaggerated (slider). Also as \
                 <a href=\"{file}\">{file}</a>.</p>\n{}\n",
                cdpr_view::page::iframe(page, file, VIEW_HEIGHT_PX)
            ));
        }
        for t in &s.tables {
            md.push_str(&format!("Data: [`{0}.csv`]({0}.csv)\n\n", t.name));
            html.push_str(&format!(
                "<p>Data: <a href=\"{0}.csv\">{0}.csv</a></p>\n",
                t.name
            ));
        }
        let pictures = s
            .figures
            .iter()
            .map(|f| (&f.title, &f.name))
            .chain(s.heatmaps.iter().map(|h| (&h.title, &h.name)));
        for (title, name) in pictures {
            md.push_str(&format!("![{title}]({name}.png)\n\n"));
            let svg_path = dir.join(format!("{name}.svg"));
            let svg = std::fs::read_to_string(&svg_path).map_err(|e| io_err(&svg_path, e))?;
            let svg = svg.trim_start_matches(|c| c != '<').to_string();
            html.push_str(&format!(
                "<figure>{svg}<figcaption>{title}</figcaption></figure>\n"
            ));
        }
    }
    html.push_str("</body></html>\n");
    let p = dir.join("report.md");
    std::fs::write(&p, md).map_err(|e| io_err(&p, e))?;
    let p = dir.join("report.html");
    std::fs::write(&p, html).map_err(|e| io_err(&p, e))
}

/// Runs the scenarios.
pub fn run_cmd(a: &ExperimentArgs) -> Result<(), CliError> {
    let scenarios: Vec<Scenario> = if a.name == "all" {
        Scenario::ALL.to_vec()
    } else {
        vec![a.name.parse::<Scenario>().ok().ok_or_else(|| {
            let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
            usage(format!(
                "unknown experiment `{}` (expected {} or all)",
                a.name,
                names.join(", ")
            ))
        })?]
    };
    std::fs::create_dir_all(&a.out).map_err(|e| io_err(&a.out, e))?;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(1000 * scenarios.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg:<16} [{bar:40}] {percent:>3}% {elapsed}")
            .map_err(|e| CliError::Internal(e.to_string()))?,
    );
    let models_dir = a.models.clone().unwrap_or_else(|| {
        let here = PathBuf::from("models");
        if here.join("icspa.json").exists() {
            here
        } else {
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models"))
        }
    });
    let models = Models::load(&models_dir);
    let start = Instant::now();
    let mut sections = Vec::new();
    let mut views = Vec::new();
    for (k, sc) in scenarios.iter().enumerate() {
        bar.set_message(sc.name());
        let base = 1000 * k as u64;
        let section = run(*sc, &models, &mut |f| {
            bar.set_position(base + (1000.0 * f) as u64)
        })
        .map_err(CliError::from)?;
        for t in &section.tables {
            write_csv(t, &a.out)?;
        }
        for f in &section.figures {
            crate::chart::write_figure(f, &a.out)?;
        }
        for h in &section.heatmaps {
            crate::chart::write_heatmap(h, &a.out)?;
        }
        if *sc == Scenario::Large16Circle {
            let file = format!("{}-view.html", sc.name());
            let page = large16_view()?;
            let p = a.out.join(&file);
            std::fs::write(&p, &page).map_err(|e| io_err(&p, e))?;
            views.push((section.name.clone(), file, page));
        }
        sections.push(section);
    }
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    write_report(&sections, &views, &a.out, seconds)?;
    println!(
        "{} scenario(s) in {seconds:.1} s: {}",
        sections.len(),
        a.out.join("report.html").display()
    );
    Ok(())
}
