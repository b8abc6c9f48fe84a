//! Fuzzing the robot-file loader (issue 21): mutated robot files (lines dropped or doubled,
//! numbers replaced by absurd ones, arrays lengthened or shortened, bytes edited) load or give
//! an error naming the file, a loaded robot round-trips through its TOML, and its straight IK
//! and tension solve return with a status — never a panic. The committed cargo-fuzz corpus
//! (fuzz/corpus/robot_toml) replays here through the same check as the fuzz target.

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestRunner};

include!("../../../fuzz/checks/robot_toml.rs");

const ABSURD: [&str; 14] = [
    "1e308",
    "-1e308",
    "1e-320",
    "-0.0",
    "0",
    "nan",
    "inf",
    "-inf",
    "1e12",
    "1e9",
    "\"text\"",
    "[]",
    "[1.0, 2.0, 3.0, 4.0]",
    "[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]",
];

fn base_texts() -> Vec<String> {
    cdpr::model::builtin_names()
        .iter()
        .map(|n| cdpr::model::builtin(n).unwrap().to_toml())
        .collect()
}

/// One edit of a robot file's lines.
#[derive(Debug, Clone)]
enum Edit {
    Drop(prop::sample::Index),
    Double(prop::sample::Index),
    /// Replace the value of a `key = value` line.
    Value(prop::sample::Index, usize),
    /// Overwrite one byte.
    Byte(prop::sample::Index, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<prop::sample::Index>().prop_map(Edit::Drop),
        any::<prop::sample::Index>().prop_map(Edit::Double),
        (any::<prop::sample::Index>(), 0..ABSURD.len()).prop_map(|(i, k)| Edit::Value(i, k)),
        (any::<prop::sample::Index>(), any::<u8>()).prop_map(|(i, b)| Edit::Byte(i, b)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> Vec<u8> {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut bytes = None;
    for e in edits {
        if lines.is_empty() {
            break;
        }
        match e {
            Edit::Drop(i) => {
                lines.remove(i.index(lines.len()));
            }
            Edit::Double(i) => {
                let k = i.index(lines.len());
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            Edit::Value(i, v) => {
                let k = i.index(lines.len());
                if let Some(eq) = lines[k].find(" = ") {
                    lines[k] = format!("{} = {}", &lines[k][..eq], ABSURD[*v]);
                }
            }
            Edit::Byte(i, b) => bytes = Some((*i, *b)),
        }
    }
    let mut out = lines.join("\n").into_bytes();
    if let Some((i, b)) = bytes {
        if !out.is_empty() {
            let k = i.index(out.len());
            out[k] = b;
        }
    }
    out
}

#[test]
fn mutated_robot_files_load_or_fail_cleanly() {
    let texts = base_texts();
    let mut runner = TestRunner::new(Config {
        cases: 2000,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/fuzz_robot_toml.txt",
        ))),
        rng_seed: RngSeed::Fixed(21),
        ..Config::default()
    });
    let strategy = (0..texts.len(), prop::collection::vec(edit(), 1..5));
    runner
        .run(&strategy, |(k, edits)| {
            check_robot_toml(&apply(&texts[k], &edits));
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_fuzz_corpus_replays() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fuzz/corpus/robot_toml");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("fuzz corpus is in the repository") {
        check_robot_toml(&std::fs::read(entry.unwrap().path()).unwrap());
        n += 1;
    }
    assert!(n > 0, "empty corpus");
}
