//! The `stiffness` scenario (issue 17 item 3): one row per pose and model on both slices,
//! every pose solved, sag softer than straight elastic cables, straight elastic cables
//! deflecting linearly under the 800 N load and sagging ones stiffening.

use cdpr_experiments::{run, Column, Models, Scenario};

fn column<'a>(t: &'a cdpr_experiments::Table, name: &str) -> &'a Column {
    t.columns.iter().find(|c| c.name() == name).unwrap()
}

fn nums<'a>(t: &'a cdpr_experiments::Table, name: &str) -> &'a [f64] {
    match column(t, name) {
        Column::Num(_, v) => v,
        _ => panic!("{name} is not numeric"),
    }
}

fn texts<'a>(t: &'a cdpr_experiments::Table, name: &str) -> &'a [String] {
    match column(t, name) {
        Column::Text(_, v) => v,
        _ => panic!("{name} is not text"),
    }
}

#[test]
fn stiffness_scenario() {
    let s = run(Scenario::Stiffness, &Models::default(), &mut |_| {}).unwrap();
    let t = &s.tables[0];
    assert_eq!(t.rows(), 2 * 2 * 13 * 13);
    assert!(texts(t, "status").iter().all(|v| v == "ok"));
    let (model, robot) = (texts(t, "cable_model"), texts(t, "robot"));
    let (k, lin, exact) = (
        nums(t, "min_translational_stiffness_n_per_m"),
        nums(t, "deflection_z_800n_mm"),
        nums(t, "exact_deflection_z_800n_mm"),
    );
    let f1 = nums(t, "lowest_frequency_hz");
    // Rows come per robot: all elastic poses, then all sagging ones, same order.
    let per = 13 * 13;
    for r in 0..2 {
        let (e, g) = (2 * r * per, (2 * r + 1) * per);
        assert_eq!(robot[e], robot[g]);
        for i in 0..per {
            assert_eq!(model[e + i], "elastic");
            assert_eq!(model[g + i], "elastic-catenary");
            assert!(
                k[g + i] < k[e + i] && f1[g + i] < f1[e + i],
                "{} row {i}",
                robot[e]
            );
            assert!(
                (lin[e + i] / exact[e + i] - 1.0).abs() < 1e-2,
                "elastic is linear"
            );
            assert!(
                lin[g + i] / exact[g + i] > 1.0,
                "sagging cables stiffen under load"
            );
            assert!(
                lin[e + i] < 0.0 && exact[g + i] < 0.0,
                "the load pushes down"
            );
        }
    }
    assert!(s.text.contains("| large16 |") && s.figures.len() == 4 && s.heatmaps.len() == 6);
}
