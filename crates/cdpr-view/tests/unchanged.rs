//! A robot without pulleys gives the page it gave before pulleys were drawn (commit 7baf563,
//! the view of issue #22): byte for byte, checked by FNV-1a 64 hashes of pages recorded then.
//! The scenes use the massless models (closed forms: the recorded bytes do not depend on the
//! iterative sag solvers, which may change in their last bits); their script and scene JSON
//! are what every page without pulleys holds. If the page changes on purpose, record the new
//! hashes (the failing assertion prints them) and say why in the commit.

use cdpr::cable::CableModel;
use cdpr::pipeline::IkStatus;
use cdpr_view::{page, NodeInput, SceneBuilder, SceneLabels, SceneSettings};

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The page of `robot` at `poses` with the same tension on every cable, drawn with `model`.
fn page_of(robot: &str, model: CableModel, poses: &[[f64; 6]], tension_n: f64) -> String {
    let robot = cdpr::model::load_robot(robot).unwrap();
    let mut b = SceneBuilder::new(&robot, model, SceneSettings::default()).unwrap();
    let tensions = vec![tension_n; robot.cable_count()];
    for (k, p) in poses.iter().enumerate() {
        b.push(&NodeInput {
            time_s: Some(0.1 * k as f64),
            pose: *p,
            tensions_n: &tensions,
            status: IkStatus::Ok,
            message: None,
        });
    }
    page::html(&b.finish(SceneLabels {
        title: format!("{} — unchanged", robot.name()),
        tension_method: "qpa".into(),
        coupling: "decoupled".into(),
        source: "test".into(),
    }))
}

#[test]
fn pages_without_pulleys_are_byte_identical_to_before() {
    let cases = [
        (
            "tho8 straight",
            page_of(
                "tho8",
                CableModel::Straight,
                &[[0.3, 0.2, 1.2, 0.0, 0.0, 0.05]],
                150.0,
            ),
        ),
        (
            "large16 elastic",
            page_of(
                "large16",
                CableModel::Elastic,
                &[
                    [1.0, -2.0, 2.0, 0.05, 0.0, 0.0],
                    [0.5, -1.0, 2.5, 0.0, 0.02, 0.1],
                    [0.0, 0.0, 3.0, 0.0, 0.0, 0.0],
                ],
                400.0,
            ),
        ),
    ];
    let got: Vec<(&str, usize, u64)> = cases
        .iter()
        .map(|(name, html)| (*name, html.len(), fnv1a(html.as_bytes())))
        .collect();
    let want: [(&str, usize, u64); 2] = [
        ("tho8 straight", 721_142, 5_223_829_297_120_297_192),
        ("large16 elastic", 724_646, 9_395_718_779_399_360_234),
    ];
    assert_eq!(got, want, "pages without pulleys changed");
}
