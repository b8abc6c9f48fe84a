//! The `pulleys` scenario: every controller runs on both robots, the full model (pulleys and
//! coupled sag) reproduces the plant, and the partial models leave larger errors.

use cdpr_experiments::{run, Column, Models, Scenario};

#[test]
fn pulleys_scenario_compares_the_controllers() {
    let section = run(Scenario::Pulleys, &Models::default(), &mut |_| {}).unwrap();
    let t = &section.tables[0];
    let col = |name: &str| t.columns.iter().find(|c| c.name() == name).unwrap().clone();
    let (Column::Text(_, robot), Column::Text(_, ctl)) = (col("robot"), col("controller")) else {
        panic!("text columns")
    };
    let (Column::Num(_, max), Column::Num(_, failed)) =
        (col("max_position_error_mm"), col("failed_nodes"))
    else {
        panic!("numeric columns")
    };
    assert_eq!(t.rows(), 10);
    let get = |r: &str, c: &str| {
        let k = (0..t.rows())
            .find(|&k| robot[k] == r && ctl[k] == c)
            .unwrap();
        (max[k], failed[k])
    };
    for r in ["large16-pulleys", "tho8-pulleys"] {
        let (full, f) = get(r, "pulleys+sag");
        assert_eq!(f, 0.0);
        assert!(full < 1e-4, "{r}: full model leaves {full} mm");
        for c in [
            "neither",
            "sag-only",
            "pulleys-only",
            "pulleys+elastic-trda",
        ] {
            let (e, f) = get(r, c);
            assert_eq!(f, 0.0, "{r} {c}");
            assert!(e > 10.0 * full, "{r} {c}: {e} mm vs {full} mm");
        }
    }
    // On the large robot the pulleys alone are worth millimetres.
    assert!(get("large16-pulleys", "sag-only").0 > 1.0);
    assert_eq!(section.figures.len(), 2);
    assert!(section.figures.iter().all(|f| f.series.len() == 5));
    assert!(section.text.contains("| large16-pulleys | pulleys+sag |"));
}
