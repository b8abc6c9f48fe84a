//! End-to-end tests of `--shard i/n` (`workspace`, `dataset icspa|cspa`, `ik --poses`) and
//! `cdpr merge`: the merged shards equal the unsharded output byte for byte, in every output
//! format, including shards that start inside the workspace evaluator's blocks, empty shards,
//! and rows that are errors; bad shards and mismatched files are usage errors.

use std::path::{Path, PathBuf};

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, temp};

fn ok(args: &[&str]) -> Vec<u8> {
    let o = cdpr(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o.stdout
}

fn usage_error(args: &[&str]) -> String {
    let o = cdpr(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `args` with `--out FILE` unsharded and as `n` shards, merges the shards, and checks
/// the bytes.
fn check_file_output(name: &str, args: &[&str], n: usize) {
    let whole = temp(&format!("{name}-whole.csv"));
    let mut a = args.to_vec();
    a.extend(["--out", s(&whole)]);
    ok(&a);
    let shards: Vec<PathBuf> = (1..=n)
        .map(|i| {
            let f = temp(&format!("{name}-{i}.csv"));
            let spec = format!("{i}/{n}");
            let mut a = args.to_vec();
            a.extend(["--out", s(&f), "--shard", &spec]);
            ok(&a);
            f
        })
        .collect();
    let merged = temp(&format!("{name}-merged.csv"));
    let mut m = vec!["merge", "--out", s(&merged)];
    m.extend(shards.iter().map(|p| s(p)));
    ok(&m);
    let (w, g) = (
        std::fs::read(&whole).unwrap(),
        std::fs::read(&merged).unwrap(),
    );
    assert!(w.len() > 100);
    assert!(w == g, "{name}: merged shards differ from the whole run");
    // to stdout too
    let mut m = vec!["merge"];
    m.extend(shards.iter().map(|p| s(p)));
    assert!(ok(&m) == w);
}

#[test]
fn workspace_shards_merge_to_the_whole_grid() {
    // 3 003 points: the LP's blocks of 2048 points are cut by the shards
    let grid = "--grid=-1.2:1.2:13,-1.2:1.2:11,0.5:1.8:21";
    for extra in [
        &["--method", "lp", "--wrench-box", "5,5,5,1,1,1"][..],
        &["--method", "hyperplane"][..],
    ] {
        let mut a = vec!["workspace", "tho8", "--criterion", "wfw", grid];
        a.extend_from_slice(extra);
        check_file_output(&format!("ws-{}", extra[1]), &a, 4);
    }
    let a = [
        "workspace",
        "planar4",
        "--criterion",
        "wcw",
        "--grid=-0.8:0.8:41,0:0:1,0.2:1.8:61",
        "--method",
        "lp",
    ];
    check_file_output("ws-wcw", &a, 3);
    // sagging cables add the straight comparison column
    let a = [
        "workspace",
        "tho8",
        "--criterion",
        "wfw",
        "--grid=-1:1:4,-1:1:3,1:1.2:2",
        "--cable",
        "catenary",
    ];
    check_file_output("ws-sag", &a, 5);
}

#[test]
fn workspace_shard_summary_names_its_points() {
    let out = temp("ws-summary.csv");
    let text = ok(&[
        "workspace",
        "tho8",
        "--criterion",
        "wfw",
        "--grid=-1:1:5,-1:1:4,1:1:1",
        "--out",
        s(&out),
        "--shard",
        "2/3",
    ]);
    let text = String::from_utf8(text).unwrap();
    assert!(text.contains("shard 2/3: points 6..13 of 20"), "{text}");
    assert!(text.contains("points 7  feasible"), "{text}");
    let rows = std::fs::read_to_string(&out).unwrap();
    assert_eq!(rows.lines().count(), 8);
    assert!(rows.starts_with("x,y,z,rx,ry,rz,feasible,margin\n"));
}

#[test]
fn dataset_shards_merge_to_the_whole_data_set() {
    check_file_output(
        "icspa",
        &["dataset", "icspa", "--samples", "2500", "--seed", "3"],
        3,
    );
    check_file_output(
        "cspa",
        &[
            "dataset",
            "cspa",
            "tho8",
            "--samples",
            "900",
            "--tension",
            "dsa",
            "--tension-ref",
            "mid",
        ],
        4,
    );
}

#[test]
fn ik_shards_merge_to_the_whole_file_in_every_format() {
    let poses = temp("poses.csv");
    let mut text = String::from("x,y,z,rx,ry,rz\n");
    for k in 0..700 {
        let t = k as f64 * 0.37;
        if k == 321 {
            text.push_str("0,0,oops,0,0,0\n"); // a row that is an error
        }
        text.push_str(&format!(
            "{},{},{},{},0,0\n",
            1.3 * t.cos(),
            1.1 * (1.7 * t).sin(),
            0.4 + (k % 17) as f64 * 0.1,
            0.02 * (3.0 * t).sin()
        ));
    }
    std::fs::write(&poses, text).unwrap();
    // three rows in five shards: two are empty
    let few = temp("three.csv");
    std::fs::write(
        &few,
        "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0.1,0,1,0,0,0\n9,9,9,0,0,0\n",
    )
    .unwrap();
    for format in ["jsonl", "json", "csv"] {
        for (file, n) in [(&poses, 9), (&few, 5)] {
            let args = [
                "ik",
                "tho8",
                "--poses",
                s(file),
                "--cable",
                "elastic-catenary",
                "--format",
                format,
            ];
            let whole = ok(&args);
            let files: Vec<PathBuf> = (1..=n)
                .map(|i| {
                    let f = temp(&format!("ik-{format}-{n}-{i}"));
                    let spec = format!("{i}/{n}");
                    let mut a = args.to_vec();
                    a.extend(["--shard", &spec]);
                    std::fs::write(&f, ok(&a)).unwrap();
                    f
                })
                .collect();
            let mut m = vec!["merge"];
            m.extend(files.iter().map(|p| s(p)));
            assert!(ok(&m) == whole, "{format} in {n} shards");
        }
    }
}

#[test]
fn bad_shards_and_mismatched_files_are_usage_errors() {
    for bad in ["0/3", "4/3", "x", "1/0"] {
        let e = usage_error(&[
            "dataset",
            "icspa",
            "--samples",
            "10",
            "--out",
            s(&temp("bad.csv")),
            "--shard",
            bad,
        ]);
        assert!(
            e.contains(&format!(
                "--shard: expected i/n with 1 ≤ i ≤ n (e.g. 2/8), got `{bad}`"
            )),
            "{e}"
        );
    }
    let e = usage_error(&["ik", "tho8", "--pose", "0,0,1,0,0,0", "--shard", "1/2"]);
    assert!(
        e.contains("--shard applies to --poses FILE.csv only"),
        "{e}"
    );
    let poses = temp("few.csv");
    std::fs::write(&poses, "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n").unwrap();
    let e = usage_error(&[
        "ik",
        "tho8",
        "--poses",
        s(&poses),
        "--format",
        "table",
        "--shard",
        "1/2",
    ]);
    assert!(e.contains("table output cannot be merged"), "{e}");
    let (a, b) = (temp("a.csv"), temp("b.csv"));
    std::fs::write(&a, "x,y\n1,2\n").unwrap();
    std::fs::write(&b, "x,z\n1,2\n").unwrap();
    let e = usage_error(&["merge", s(&a), s(&b)]);
    assert!(
        e.contains("its header differs from the first shard's"),
        "{e}"
    );
    std::fs::write(&b, "{\"x\":1}\n").unwrap();
    let e = usage_error(&["merge", s(&a), s(&b)]);
    assert!(e.contains("not the same kind of output"), "{e}");
    std::fs::write(&b, "[\n{\"x\":1}\n").unwrap();
    let e = usage_error(&["merge", s(&b)]);
    assert!(e.contains("not a JSON array of cdpr output"), "{e}");
    let e = usage_error(&["merge", s(&temp("missing.csv"))]);
    assert!(e.contains("cannot open"), "{e}");
}
