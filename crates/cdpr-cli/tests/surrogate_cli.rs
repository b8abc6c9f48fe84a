//! End-to-end tests of `cdpr dataset`, `train`, `predict`, `eval` and `ik --cable icspa:…`:
//! outputs, per-row statuses, exit code 2 for bad input.

use std::process::Output;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, temp_arg};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "stderr: {}", text(&o.stderr));
}

fn usage_error(o: &Output, needle: &str) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains(needle),
        "stderr: {}",
        text(&o.stderr)
    );
}

/// A small data set and model; `tag` keeps the files of tests running in parallel apart.
fn icspa_model(tag: &str) -> (String, String) {
    let (data, model) = (
        temp_arg(&format!("icspa-{tag}.csv")),
        temp_arg(&format!("icspa-{tag}.json")),
    );
    let o = cdpr(&[
        "dataset",
        "icspa",
        "--samples",
        "300",
        "--seed",
        "4",
        "--out",
        &data,
    ]);
    ok(&o);
    assert!(text(&o.stderr).contains("wrote 300 samples"));
    let o = cdpr(&[
        "train",
        "--data",
        &data,
        "--kind",
        "icspa-scaled",
        "--mf-count",
        "3",
        "--epochs",
        "5",
        "--out",
        &model,
    ]);
    ok(&o);
    assert!(text(&o.stderr).contains("9 rules"));
    (data, model)
}

#[test]
fn icspa_dataset_train_predict_eval() {
    let (data, model) = icspa_model("predict");
    let csv = std::fs::read_to_string(&data).unwrap();
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("chord_m,vertical_m,horizontal_m,tension_n,diameter_m,sag_correction_m"));
    // Same seed, same file.
    let again = temp_arg("icspa-again.csv");
    ok(&cdpr(&[
        "dataset",
        "icspa",
        "--samples",
        "300",
        "--seed",
        "4",
        "--out",
        &again,
    ]));
    assert_eq!(csv, std::fs::read_to_string(&again).unwrap());

    let input = temp_arg("predict-in.csv");
    std::fs::write(
        &input,
        "chord_m,vertical_m,tension_n,diameter_m\n5,-3,200,0.005\n30,-3,200,0.005\n5,oops,200,0.005\n",
    )
    .unwrap();
    let o = cdpr(&["predict", "--model", &model, "--input", &input]);
    ok(&o);
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "chord_m,vertical_m,tension_n,diameter_m,sag_correction_m,in_domain,status,message"
    );
    assert!(lines[1].ends_with(",true,ok,"), "{}", lines[1]);
    assert!(lines[2].ends_with(",false,ok,"), "{}", lines[2]);
    assert!(
        lines[3].contains(",error,") && lines[3].contains("oops"),
        "{}",
        lines[3]
    );
    let sag: f64 = lines[1].split(',').nth(4).unwrap().parse().unwrap();
    assert!(sag > 0.0 && sag < 0.01);

    let o = cdpr(&["eval", "--model", &model, "--input", &data, "--repeat", "1"]);
    ok(&o);
    let out = text(&o.stdout);
    assert!(out.contains("rmse_mm") && out.contains("ratio"), "{out}");
    let o = cdpr(&[
        "eval", "--model", &model, "--input", &data, "--json", "--repeat", "1",
    ]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["rows"], 300);
    assert!(v["all"]["rmse_mm"].as_f64().unwrap() < 0.1);
    assert!(v["time_ratio_percent"].as_f64().unwrap() > 0.0);
}

#[test]
fn ik_with_an_icspa_file() {
    let (_, model) = icspa_model("ik");
    let cable = format!("icspa:{model}");
    let o = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "0,0,1,0,0,0",
        "--cable",
        &cable,
        "--format",
        "json",
    ]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cable_model"], "icspa-scaled");
    assert_eq!(v["in_domain"], true);
    let c = &v["cables"][0];
    assert!(c["max_deflection_m"].is_null());
    let (l, chord, sag) = (
        c["length_m"].as_f64().unwrap(),
        c["chord_m"].as_f64().unwrap(),
        c["sag_correction_m"].as_f64().unwrap(),
    );
    assert_eq!(l, chord + sag);
    // The wrong prefix, a coupled request and a missing file are usage errors.
    usage_error(
        &cdpr(&[
            "ik",
            "tho8",
            "--pose",
            "0,0,1,0,0,0",
            "--cable",
            &format!("cspa:{model}"),
        ]),
        "holds a icspa-scaled model",
    );
    usage_error(
        &cdpr(&[
            "ik",
            "tho8",
            "--pose",
            "0,0,1,0,0,0",
            "--cable",
            &cable,
            "--coupling",
            "coupled",
        ]),
        "coupled",
    );
    usage_error(
        &cdpr(&[
            "ik",
            "tho8",
            "--pose",
            "0,0,1,0,0,0",
            "--cable",
            "icspa:/no/such.json",
        ]),
        "/no/such.json",
    );
}

#[test]
fn cspa_dataset_train_predict() {
    let (data, model) = (temp_arg("cspa.csv"), temp_arg("cspa.json"));
    let o = cdpr(&[
        "dataset",
        "cspa",
        "tho8",
        "--tension",
        "qpa",
        "--samples",
        "150",
        "--seed",
        "3",
        "--box=-0.5:0.5,-0.5:0.5,0.8:1.2,0:0,0:0,0:0",
        "--out",
        &data,
    ]);
    ok(&o);
    assert!(text(&o.stderr).contains("dropped"));
    let csv = std::fs::read_to_string(&data).unwrap();
    assert!(csv.starts_with("# cdpr dataset cspa robot=tho8 tension=qpa"));
    assert!(csv.lines().nth(1).unwrap().ends_with("sag_correction_m_7"));
    let o = cdpr(&[
        "train",
        "--data",
        &data,
        "--kind",
        "cspa",
        "--mf-count",
        "2,2,1,1,1,1",
        "--epochs",
        "2",
        "--out",
        &model,
    ]);
    ok(&o);
    assert!(text(&o.stderr).contains("8 cables"));
    let input = temp_arg("poses.csv");
    std::fs::write(&input, "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0,0,1.5,0,0,0\n").unwrap();
    let o = cdpr(&["predict", "--model", &model, "--input", &input]);
    ok(&o);
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("x,y,z,rx,ry,rz,sag_correction_m_0,"));
    assert!(lines[1].contains(",true,ok"));
    assert!(
        lines[2].contains(",false,ok"),
        "outside the box: {}",
        lines[2]
    );
    // The model refuses another tension method in ik.
    usage_error(
        &cdpr(&[
            "ik",
            "tho8",
            "--pose",
            "0,0,1,0,0,0",
            "--tension",
            "dsa",
            "--cable",
            &format!("cspa:{model}"),
        ]),
        "trained with --tension qpa",
    );
}

#[test]
fn bad_inputs_exit_with_code_2() {
    let bad = temp_arg("bad.csv");
    std::fs::write(&bad, "chord_m,tension_n\n1,2\n").unwrap();
    usage_error(
        &cdpr(&[
            "train",
            "--data",
            &bad,
            "--kind",
            "icspa",
            "--out",
            &temp_arg("x.json"),
        ]),
        "no column `vertical_m`",
    );
    let (data, model) = icspa_model("bad");
    usage_error(
        &cdpr(&[
            "train",
            "--data",
            &data,
            "--kind",
            "icspa",
            "--mf-count",
            "3,3,3",
            "--out",
            &temp_arg("y.json"),
        ]),
        "--mf-count",
    );
    usage_error(
        &cdpr(&[
            "train",
            "--data",
            &data,
            "--kind",
            "cspa",
            "--out",
            &temp_arg("y.json"),
        ]),
        "metadata",
    );
    let junk = temp_arg("junk.json");
    std::fs::write(&junk, "{\"format\": \"x\"}").unwrap();
    usage_error(
        &cdpr(&["predict", "--model", &junk, "--input", &data]),
        "junk.json",
    );
    usage_error(
        &cdpr(&["predict", "--model", &model, "--input", &bad]),
        "vertical_m",
    );
    usage_error(
        &cdpr(&[
            "dataset",
            "cspa",
            "tho8",
            "--box",
            "1:0,0:1,0:1,0:1,0:1,0:1",
            "--out",
            &temp_arg("z.csv"),
        ]),
        "lo > hi",
    );
    usage_error(
        &cdpr(&[
            "dataset",
            "icspa",
            "--samples",
            "0",
            "--out",
            &temp_arg("z.csv"),
        ]),
        "--samples",
    );
}
