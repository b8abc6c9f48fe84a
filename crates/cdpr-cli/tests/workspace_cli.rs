//! End-to-end tests of `cdpr workspace`: CSV columns and order, grid endpoints, both spellings
//! of negative values, orientation grids, summary, pictures, method agreement, bad flags.

use std::path::PathBuf;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, stderr, stdout, temp};

fn rows(path: &PathBuf) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn csv_has_the_columns_endpoints_and_row_major_order() {
    let out = temp("planar.csv");
    let o = cdpr(&[
        "workspace",
        "planar4",
        "--criterion",
        "wcw",
        "--grid=-1:1:3,0:0:1,0:2:5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = rows(&out);
    assert_eq!(
        r[0],
        ["x", "y", "z", "rx", "ry", "rz", "feasible", "margin"]
    );
    assert_eq!(r.len(), 1 + 15);
    let xz: Vec<(f64, f64)> = r[1..]
        .iter()
        .map(|v| (v[0].parse().unwrap(), v[2].parse().unwrap()))
        .collect();
    assert_eq!(xz[0], (-1.0, 0.0));
    assert_eq!(xz[1], (-1.0, 0.5));
    assert_eq!(xz[4], (-1.0, 2.0));
    assert_eq!(xz[5], (0.0, 0.0));
    assert_eq!(xz[14], (1.0, 2.0));
    for v in &r[1..] {
        assert!(v[6] == "true" || v[6] == "false", "{v:?}");
        let m: f64 = v[7].parse().unwrap();
        assert!((0.0..=1.0).contains(&m));
    }
    // the centre of planar4 is wrench-closure, the anchor corners are not
    assert_eq!(r[1 + 7][6], "true", "{:?}", r[8]);
    assert_eq!(r[1][6], "false");
    let s = stdout(&o);
    assert!(s.contains("points 15"), "{s}");
    assert!(s.contains("feasible"), "{s}");
    assert!(s.contains("points/s"), "{s}");
}

#[test]
fn negative_values_work_with_a_space_too() {
    let (a, b) = (temp("eq.csv"), temp("space.csv"));
    let common = ["workspace", "camera4", "--criterion", "wfw"];
    let o1 = cdpr(
        &[
            &common[..],
            &["--grid=-3:3:4,-3:3:3,0.5:4:3", "--out", a.to_str().unwrap()],
        ]
        .concat(),
    );
    let o2 = cdpr(
        &[
            &common[..],
            &[
                "--grid",
                "-3:3:4,-3:3:3,0.5:4:3",
                "--out",
                b.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    assert!(
        o1.status.success() && o2.status.success(),
        "{}{}",
        stderr(&o1),
        stderr(&o2)
    );
    assert_eq!(rows(&a), rows(&b));
    assert_eq!(rows(&a).len(), 1 + 36);
}

#[test]
fn orientation_grid_at_a_fixed_position() {
    let out = temp("orient.csv");
    let o = cdpr(&[
        "workspace",
        "tho8",
        "--criterion",
        "wfw",
        "--position",
        "0,0,1",
        "--orientation-grid=-0.3:0.3:3,-0.3:0.3:3,0:0:1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = rows(&out);
    assert_eq!(r.len(), 1 + 9);
    for v in &r[1..] {
        assert_eq!(&v[..3], ["0", "0", "1"]);
    }
    assert_eq!(&r[1][3..6], ["-0.3", "-0.3", "0"]);
    assert_eq!(&r[9][3..6], ["0.3", "0.3", "0"]);
    // the level pose in the middle holds its weight
    assert_eq!(r[5][6], "true");
    assert!(stdout(&o).contains("rad"), "{}", stdout(&o));
}

#[test]
fn lp_and_hyperplane_agree_on_a_box_grid() {
    let (a, b) = (temp("hp.csv"), temp("lp.csv"));
    let args = |method: &str, out: &PathBuf| {
        cdpr(&[
            "workspace",
            "tho8",
            "--criterion",
            "wfw",
            "--grid=-1.8:1.8:5,-1.8:1.8:4,0.4:3.2:4",
            "--wrench-box",
            "20,20,20,2,2,2",
            "--payload-kg",
            "10",
            "--method",
            method,
            "--margin",
            "tension-distance",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (o1, o2) = (args("hyperplane", &a), args("lp", &b));
    assert!(
        o1.status.success() && o2.status.success(),
        "{}{}",
        stderr(&o1),
        stderr(&o2)
    );
    let (ra, rb) = (rows(&a), rows(&b));
    assert_eq!(ra.len(), rb.len());
    let mut both = [0, 0];
    for (x, y) in ra[1..].iter().zip(&rb[1..]) {
        assert_eq!(x[..6], y[..6]);
        let (mx, my): (f64, f64) = (x[7].parse().unwrap(), y[7].parse().unwrap());
        assert!((mx - my).abs() < 1e-6 * (1.0 + mx.abs()), "{x:?} vs {y:?}");
        if mx.abs() > 1e-6 {
            assert_eq!(x[6], y[6]);
            both[usize::from(x[6] == "true")] += 1;
        }
    }
    assert!(both[0] > 0 && both[1] > 0, "{both:?}");
}

#[test]
fn pictures_in_png_and_svg() {
    for ext in ["png", "svg"] {
        let (out, plot) = (
            temp(&format!("p-{ext}.csv")),
            temp(&format!("slices.{ext}")),
        );
        let o = cdpr(&[
            "workspace",
            "tho8",
            "--criterion",
            "wfw",
            "--grid=-2.4:2.4:9,-2.4:2.4:9,0.2:3.6:8",
            "--out",
            out.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let bytes = std::fs::read(&plot).unwrap();
        if ext == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            assert!(bytes.len() > 10_000);
        } else {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.contains("<svg"));
            assert!(text.contains("tho8"));
            assert!(text.contains("capacity margin"));
            assert!(text.contains("z = 0.2"));
        }
    }
}

#[test]
fn bad_flags_exit_2_with_a_message() {
    let out = temp("bad.csv");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1,0:0:1,0:2:3",
                "--out",
                o,
            ],
            "--grid",
        ),
        (
            vec!["--criterion", "wcw", "--grid", "-1:1:3,0:0:1", "--out", o],
            "--grid",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:x,0:0:1,0:2:3",
                "--out",
                o,
            ],
            "count",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:0,0:0:1,0:2:3",
                "--out",
                o,
            ],
            "at least 1",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "1:-1:3,0:0:1,0:2:3",
                "--out",
                o,
            ],
            "end",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:3,-1:1:3,0:2:3",
                "--out",
                o,
            ],
            "`y`",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--plot",
                "a.jpg",
            ],
            ".png or .svg",
        ),
        (
            vec![
                "--criterion",
                "wfw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--cable",
                "catenary",
                "--margin",
                "capacity",
            ],
            "tension slack",
        ),
        (
            vec![
                "--criterion",
                "wfw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--method",
                "lp",
                "--margin",
                "capacity",
            ],
            "tension distance",
        ),
        (
            vec![
                "--criterion",
                "wfw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--wrench-box",
                "1,1,-1,0,0,0",
            ],
            "--wrench-box",
        ),
        (
            vec![
                "--criterion",
                "wfw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--wrench-box",
                "1,1",
            ],
            "--wrench-box",
        ),
        (
            vec![
                "--criterion",
                "wfw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--payload-kg",
                "-2",
            ],
            "--payload-kg",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
                "--wrench-box",
                "1,1,1,0,0,0",
            ],
            "wfw only",
        ),
        (
            vec![
                "--criterion",
                "xyz",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                o,
            ],
            "xyz",
        ),
        (
            vec!["--criterion", "wcw", "--grid", "-1:1:3,0:0:1,0:2:3"],
            "--out",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--orientation-grid",
                "0:0:1,-1:1:3,0:0:1",
                "--out",
                o,
            ],
            "--position",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:3,0:0:1,0:2:3",
                "--out",
                "/nonexistent-dir/x.csv",
            ],
            "--out",
        ),
        (
            vec![
                "--criterion",
                "wcw",
                "--grid",
                "-1:1:3,0:0:1,0:0:1",
                "--out",
                o,
                "--plot",
                "p.png",
            ],
            "two axes",
        ),
    ];
    for (args, needle) in cases {
        let full = [&["workspace", "planar4"][..], &args[..]].concat();
        let r = cdpr(&full);
        assert_eq!(r.status.code(), Some(2), "{full:?}: {}", stderr(&r));
        assert!(
            stderr(&r).contains(needle),
            "{full:?}: `{}` lacks `{needle}`",
            stderr(&r)
        );
    }
    let r = cdpr(&[
        "workspace",
        "nosuchrobot",
        "--criterion",
        "wcw",
        "--grid",
        "0:0:1,0:0:1,0:0:1",
        "--out",
        o,
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("nosuchrobot"));
}
