//! `cdpr experiment`: every scenario writes its CSV (one row per node), PNG and SVG pictures
//! and a report section.

#[path = "support/cli.rs"]
mod cli;
use cli::cdpr;

#[test]
fn all_scenarios_write_data_pictures_and_report() {
    let dir = std::env::temp_dir().join(format!("cdpr-experiment-{}", std::process::id()));
    let o = cdpr(&["experiment", "all", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["fig4-21", "fig4-27", "large16-circle"] {
        let csv = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
        assert_eq!(csv.lines().count(), 1 + 126, "{name}: one row per node");
        for fig in ["sag", "tension-dsa", "tension-qpa", "length"] {
            for ext in ["png", "svg"] {
                let p = dir.join(format!("{name}-{fig}.{ext}"));
                assert!(
                    std::fs::metadata(&p).unwrap().len() > 1000,
                    "{}",
                    p.display()
                );
            }
        }
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for heading in [
        "Fig. 4.21",
        "Fig. 4.27",
        "Large CDPR",
        "Table 4.8",
        "Accuracy",
        "Workspace",
        "Sensitivity",
    ] {
        assert!(md.contains(heading), "report lacks {heading}");
    }
    for h in ["sensitivity-heatmap-sag", "sensitivity-heatmap-error"] {
        for ext in ["png", "svg"] {
            assert!(
                dir.join(format!("{h}.{ext}")).exists(),
                "two-factor heat map {h}.{ext}"
            );
        }
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("<svg"), "pictures are embedded");
    // The 3D view of the large16 circle (issue #22), embedded whole: the page, escaped, in
    // one iframe's srcdoc (view_cli.rs checks the page's scene against the library).
    let view = std::fs::read_to_string(dir.join("large16-circle-view.html")).unwrap();
    assert_eq!(html.matches("<iframe").count(), 1, "one embedded view");
    assert!(html.contains(&format!(
        "srcdoc=\"{}\"></iframe>",
        cdpr_view::page::escape(&view)
    )));
    assert!(view.contains("\"robot\":\"large16\""));
    let ws = std::fs::read_to_string(dir.join("workspace.csv")).unwrap();
    assert_eq!(
        ws.lines().count(),
        1 + 2 * 25 * 25 * 5,
        "one row per grid point"
    );
    assert!(ws.lines().next().unwrap().contains("feasible_sag_qpa"));
    for robot in ["tho8", "large16"] {
        for fig in ["slice", "fraction"] {
            let p = dir.join(format!("workspace-{robot}-{fig}.png"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }
    // Table 4.8: tho8 × {dsa, qpa} × (4 physical models + CSPA + ICSPA), large16 × 2 × (4 + ICSPA).
    let table = std::fs::read_to_string(dir.join("table4-8.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 2 * 6 + 2 * 5);
    for (name, sur) in [
        ("fig4-21", "cspa"),
        ("fig4-27", "cspa"),
        ("fig4-27", "icspa"),
        ("large16-circle", "icspa"),
    ] {
        assert!(
            dir.join(format!("{name}-sag-{sur}.png")).exists(),
            "{name} {sur}"
        );
        assert!(
            md.contains(&format!("{sur} against TRDA")),
            "{name} compares {sur}"
        );
    }
    let nodes = std::fs::read_to_string(dir.join("accuracy-large16-circle.csv")).unwrap();
    assert_eq!(nodes.lines().count(), 1 + 126);
    assert!(md.contains("coupled"), "accuracy compares compensations");
    // Sensitivity: a tidy CSV, one row per setting × quantity (12 quantities per setting).
    let tidy = std::fs::read_to_string(dir.join("sensitivity.csv")).unwrap();
    let mut lines = tidy.lines();
    assert_eq!(
        lines.next(),
        Some("robot,factor,value,factor2,value2,quantity,result,unit")
    );
    let rows: Vec<&str> = lines.collect();
    assert!(
        rows.len() >= 12 * 40 && rows.len() % 12 == 0,
        "{}",
        rows.len()
    );
    for q in [
        "sag_max",
        "elongation_max",
        "error_max_trda",
        "feasible_fraction",
    ] {
        assert!(rows.iter().any(|r| r.contains(&format!(",{q},"))), "{q}");
    }
    assert!(dir.join("sensitivity-error-vs-frame.png").exists());
    assert!(md.contains("|error(trda)| > max |error(none)|"));
}

#[test]
fn unknown_experiment_exits_2() {
    let o = cdpr(&["experiment", "fig9-99", "--out", "/tmp/never"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fig9-99"));
}
