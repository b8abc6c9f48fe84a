//! What the command-line tests share: running the `cdpr` binary, reading what it wrote, the
//! repository's example robots, and scratch files in a folder of the test binary's own (named
//! after it and its process, so test binaries running side by side never collide).
//! Included by each test as `#[path = "support/cli.rs"] mod cli;`.
#![allow(dead_code)] // each test binary uses its part

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `cdpr` with `args` and waits for it.
pub fn cdpr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .output()
        .expect("run cdpr")
}

/// What the run wrote to standard output.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// What the run wrote to standard error.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output of a run that must have succeeded (else the panic shows its stderr).
pub fn ok_stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", stderr(o));
    stdout(o)
}

/// Standard output of a successful run, one JSON document.
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("one JSON document")
}

/// Standard output, one JSON object a line (the run's exit status is not checked).
pub fn json_lines(o: &Output) -> Vec<serde_json::Value> {
    stdout(o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object a line"))
        .collect()
}

/// A file of the repository (`path` relative to its root).
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// The path of `examples/robots/NAME` (give the extension).
pub fn example(name: &str) -> String {
    repo(&format!("examples/robots/{name}"))
        .to_string_lossy()
        .into_owned()
}

fn tag() -> String {
    let exe = std::env::current_exe().expect("the test binary's path");
    let stem = exe.file_stem().map(|s| s.to_string_lossy().into_owned());
    format!("cli-{}", stem.unwrap_or_default())
}

/// The path of a scratch file `name` (nothing is written).
pub fn temp(name: &str) -> PathBuf {
    cdpr_testkit::temp_path(&tag(), name)
}

/// `temp(name)` as text, for the command line.
pub fn temp_arg(name: &str) -> String {
    temp(name).to_string_lossy().into_owned()
}

/// Writes `bytes` to the scratch file `name` and returns its path.
pub fn temp_file(name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    cdpr_testkit::temp_file(&tag(), name, bytes)
}
