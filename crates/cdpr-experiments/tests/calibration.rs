//! The `calibration` scenario: every row computed, the sag-aware calibration at the noise
//! level on the held-out poses of both robots, the straight-cable one biased on large16.

use cdpr_experiments::{run, Column, Models, Scenario};

fn column<'a>(t: &'a cdpr_experiments::Table, name: &str) -> &'a Column {
    t.columns.iter().find(|c| c.name() == name).unwrap()
}

#[test]
fn calibration_scenario_compares_the_models() {
    let section = run(Scenario::Calibration, &Models::default(), &mut |_| {}).unwrap();
    let t = &section.tables[0];
    assert_eq!(t.rows(), 8);
    let (Column::Text(_, robot), Column::Text(_, model), Column::Num(_, held)) = (
        column(t, "robot"),
        column(t, "model"),
        column(t, "held_out_rms_position_mm"),
    ) else {
        panic!("column types")
    };
    for k in 0..8 {
        let (r, m, h) = (&robot[k], &model[k], held[k]);
        if m.starts_with("nominal") {
            assert!(h > 10.0, "{r} {m}: {h} mm");
        } else if m.starts_with("sag-aware") {
            assert!(h < 0.25, "{r} {m}: {h} mm (noise 0.17 mm)");
        } else if r == "large16" {
            assert!(h > 3.0, "{r} {m}: {h} mm");
        }
    }
    assert!(section.text.contains("straight-cable calibration predicts"));
    assert_eq!(section.figures[0].series.len(), 4);
}
