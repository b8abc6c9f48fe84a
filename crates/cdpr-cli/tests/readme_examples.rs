//! The README's command-line tour stays true: every ```` ```text ```` block that starts with
//! `$ cdpr …` is run and its output compared with the block. Numbers match to a millionth
//! (of themselves, or of the largest number on their line: round-off entries of a stiffness
//! matrix); words and punctuation exactly; a line `…` in the block stands for any number of
//! output lines. Commands with `…` in them are sketches, and `cdpr calibrate`'s needs the
//! measurements that `examples/08_calibration_data` writes (its own tests are in
//! `calibrate_cli.rs`): both are skipped.

use std::path::Path;
use std::process::Command;

/// Words, punctuation marks and numbers, in order.
fn tokens(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let chars: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let starts_number = c.is_ascii_digit()
            || ((c == '-' || c == '+' || c == '.')
                && chars
                    .get(i + 1)
                    .is_some_and(|n| n.is_ascii_digit() || *n == '.'));
        if c.is_whitespace() {
            i += 1;
        } else if starts_number {
            let mut j = i + 1;
            while j < chars.len() {
                let d = chars[j];
                let exponent_sign = (d == '-' || d == '+') && matches!(chars[j - 1], 'e' | 'E');
                if d.is_ascii_digit() || d == '.' || d == 'e' || d == 'E' || exponent_sign {
                    j += 1;
                } else {
                    break;
                }
            }
            out.push(chars[i..j].iter().collect());
            i = j;
        } else if c.is_alphanumeric() || c == '_' {
            let mut j = i + 1;
            while j < chars.len() && (chars[j].is_alphanumeric() || chars[j] == '_') {
                j += 1;
            }
            out.push(chars[i..j].iter().collect());
            i = j;
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

/// Whether output line `actual` matches README line `expected` (module docs).
fn line_matches(actual: &str, expected: &str) -> bool {
    let (a, e) = (tokens(actual), tokens(expected));
    if a.len() != e.len() {
        return false;
    }
    let scale = e
        .iter()
        .filter_map(|t| t.parse::<f64>().ok())
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(&e)
        .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(x), Ok(y)) => (x - y).abs() <= 1e-6 * (x.abs().max(y.abs()) + scale) + 1e-9,
            _ => x == y,
        })
}

/// Whether `output` matches the README `block` (lines; `…` skips any number of lines).
fn block_matches(output: &[&str], block: &[&str]) -> Result<(), String> {
    let mut k = 0;
    let mut skipping = false;
    for line in block {
        if line.trim() == "…" {
            skipping = true;
            continue;
        }
        loop {
            let Some(actual) = output.get(k) else {
                return Err(format!("README line not in the output: {line}"));
            };
            k += 1;
            if line_matches(actual, line) {
                break;
            }
            if !skipping {
                return Err(format!("README:  {line}\noutput:  {actual}"));
            }
        }
        skipping = false;
    }
    if k < output.len() && !skipping {
        return Err(format!("output goes on: {}", output[k]));
    }
    Ok(())
}

#[test]
fn readme_tokens_and_lines_match_with_tolerances() {
    assert_eq!(
        tokens("pose (0.5, -3e-2)"),
        ["pose", "(", "0.5", ",", "-3e-2", ")"]
    );
    assert!(line_matches("x 1.0000001 y", "x 1.0 y"));
    assert!(!line_matches("iterations 10", "iterations 20"));
    // Round-off entries beside large ones.
    assert!(line_matches(
        "x 1.13865e5 -9.98e-10",
        "x 1.13865e5 -2.04e-8"
    ));
    assert!(block_matches(&["a 1", "b 2", "c 3"], &["a 1", "…", "c 3"]).is_ok());
    assert!(block_matches(&["a 1", "b 2"], &["a 1"]).is_err());
}

#[test]
fn readme_command_line_examples_print_what_the_readme_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let dir = cdpr_testkit::temp_file("readme", "README.md", &readme);
    let dir = dir.parent().unwrap();
    let mut run = 0;
    let mut failures = Vec::new();
    for block in readme.split("```text\n").skip(1) {
        let block = block.split("```").next().unwrap_or("");
        let lines: Vec<&str> = block.lines().collect();
        let Some(command) = lines.first().and_then(|l| l.strip_prefix("$ cdpr ")) else {
            continue;
        };
        if command.contains('…') || command.starts_with("calibrate ") {
            continue;
        }
        let args: Vec<String> = command
            .split_whitespace()
            .map(|a| match a.strip_prefix("examples/") {
                Some(rest) => root.join("examples").join(rest).display().to_string(),
                None => a.to_string(),
            })
            .collect();
        let out = Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args(&args)
            .current_dir(dir)
            .output()
            .expect("run cdpr");
        assert!(
            out.status.success(),
            "`cdpr {command}`: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8(out.stdout).unwrap();
        let output: Vec<&str> = stdout.lines().collect();
        if let Err(e) = block_matches(&output, &lines[1..]) {
            failures.push(format!("`cdpr {command}`:\n{e}"));
        }
        run += 1;
    }
    assert!(run >= 7, "only {run} README examples found");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
