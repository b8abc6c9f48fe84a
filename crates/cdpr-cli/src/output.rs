//! Writes reports as table, json, jsonl or csv to stdout, streaming.

use std::io::{BufWriter, Write};
use std::path::Path;

use serde::Serialize;

use crate::args::Format;
use crate::error::CliError;

/// Something a command prints once per input row.
pub trait Report: Serialize {
    /// CSV column names.
    fn csv_header(&self) -> Vec<String>;
    /// CSV rows of this report (`row` is the 0-based input row).
    fn csv_rows(&self, row: usize) -> Vec<Vec<String>>;
    /// A human-readable block.
    fn table(&self) -> String;
}

/// Writes reports in order.
pub struct Emitter {
    format: Format,
    // `Stdout` (locked per flush), not `StdoutLock`: the batch pipeline writes from a
    // worker thread; or a file (`Emitter::to_file`).
    out: BufWriter<Box<dyn Write + Send>>,
    count: usize,
    single: bool,
}

impl Emitter {
    /// `single`: the command has exactly one result (json prints an object, not an array).
    pub fn new(format: Format, single: bool) -> Emitter {
        Emitter {
            format,
            out: BufWriter::with_capacity(1 << 16, Box::new(std::io::stdout())),
            count: 0,
            single,
        }
    }

    /// Like [`Emitter::new`], writing to the file `path` (created or truncated) instead of
    /// stdout when given.
    pub fn to_file(format: Format, single: bool, path: Option<&Path>) -> Result<Emitter, CliError> {
        let Some(path) = path else {
            return Ok(Emitter::new(format, single));
        };
        let file = std::fs::File::create(path).map_err(|e| {
            crate::error::usage(format!("--out {}: cannot create: {e}", path.display()))
        })?;
        Ok(Emitter {
            format,
            out: BufWriter::with_capacity(1 << 16, Box::new(file)),
            count: 0,
            single,
        })
    }

    /// Writes one report.
    pub fn emit<R: Report>(&mut self, r: &R) -> Result<(), CliError> {
        let text = render(self.format, self.single, r, self.count)?;
        self.emit_rendered(&text)
    }

    /// Writes a report already turned into text by [`render`] (with the right row index).
    pub fn emit_rendered(&mut self, text: &str) -> Result<(), CliError> {
        self.out.write_all(text.as_bytes())?;
        self.count += 1;
        Ok(())
    }

    /// Writes the text of `reports` consecutive reports already rendered (in order, with the
    /// right row indices) into one buffer.
    pub fn emit_block(&mut self, text: &[u8], reports: usize) -> Result<(), CliError> {
        self.out.write_all(text)?;
        self.count += reports;
        Ok(())
    }

    /// Closes the json array and flushes.
    pub fn finish(mut self) -> Result<(), CliError> {
        if self.format == Format::Json && !self.single {
            if self.count == 0 {
                writeln!(self.out, "[]")?;
            } else {
                writeln!(self.out, "\n]")?;
            }
        }
        self.out.flush()?;
        Ok(())
    }
}

/// The text of report number `row` (0-based) in `format`: a pure function of the report and
/// its position, so batches render in parallel and write in order.
pub fn render<R: Report>(
    format: Format,
    single: bool,
    r: &R,
    row: usize,
) -> Result<String, CliError> {
    render_at(format, single, r, row, row)
}

/// Like [`render`] for the report at `position` (0-based) of this output that stands for input
/// row `row` (they differ in a `--shard`, whose output starts with its first row, header and
/// all, but numbers the rows as the whole batch does).
pub fn render_at<R: Report>(
    format: Format,
    single: bool,
    r: &R,
    position: usize,
    row: usize,
) -> Result<String, CliError> {
    let json =
        |r: &R| serde_json::to_string(r).map_err(|e| CliError::Internal(format!("JSON: {e}")));
    let mut out = String::new();
    match format {
        Format::Jsonl => {
            out.push_str(&json(r)?);
            out.push('\n');
        }
        Format::Json if single => {
            out.push_str(
                &serde_json::to_string_pretty(r)
                    .map_err(|e| CliError::Internal(format!("JSON: {e}")))?,
            );
            out.push('\n');
        }
        Format::Json => {
            out.push_str(if position == 0 { "[\n" } else { ",\n" });
            out.push_str(&json(r)?);
        }
        Format::Csv => {
            if position == 0 {
                out.push_str(&r.csv_header().join(","));
                out.push('\n');
            }
            for line in r.csv_rows(row) {
                out.push_str(&line.join(","));
                out.push('\n');
            }
        }
        Format::Table => {
            if position > 0 {
                out.push('\n');
            }
            out.push_str(&r.table());
        }
    }
    Ok(out)
}

/// A float for CSV: the shortest representation that round-trips (scientific notation for
/// very small or large magnitudes); empty for NaN.
pub fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v != 0.0 && (v.abs() < 1e-5 || v.abs() >= 1e15) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Serialises NaN as JSON `null` (serde_json does that already); kept for symmetry.
pub fn pose_text(p: &[f64; 6]) -> String {
    p.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", ")
}
