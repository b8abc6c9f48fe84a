//! `cdpr merge SHARD… [--out FILE]`: joins the outputs of `--shard 1/n … n/n` (of
//! `workspace`, `dataset` or `ik --poses`) into the output of the whole run, byte for byte.
//!
//! A shard is a contiguous block of rows, so joining is concatenation once the repeated parts
//! are dropped: CSV files keep the first file's `#` lines and header (every file must have
//! the same), JSON arrays are re-joined into one array, JSON lines are concatenated. Empty
//! files (a CSV or JSON-lines shard without rows) contribute nothing. Streams: constant
//! memory whatever the size.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use clap::Args;

use crate::error::{usage, CliError};

/// Arguments of `cdpr merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output files, in shard order (1/n first).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Write the merged output to this file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// What the shards hold, from the first byte of the first non-empty one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Csv,
    Json,
    JsonLines,
}

struct Shard {
    name: String,
    reader: BufReader<File>,
}

impl Shard {
    fn open(path: &Path) -> Result<Shard, CliError> {
        let name = path.display().to_string();
        let f = File::open(path).map_err(|e| usage(format!("{name}: cannot open: {e}")))?;
        Ok(Shard {
            name,
            reader: BufReader::with_capacity(1 << 16, f),
        })
    }

    /// The next line with its `\n` (empty at the end of the file).
    fn line(&mut self, buf: &mut Vec<u8>) -> Result<bool, CliError> {
        buf.clear();
        self.reader
            .read_until(b'\n', buf)
            .map_err(|e| usage(format!("{}: cannot read: {e}", self.name)))?;
        Ok(!buf.is_empty())
    }

    fn first_byte(&mut self) -> Result<Option<u8>, CliError> {
        let b = self
            .reader
            .fill_buf()
            .map_err(|e| usage(format!("{}: cannot read: {e}", self.name)))?;
        Ok(b.first().copied())
    }
}

/// Runs `cdpr merge`.
pub fn run(a: &MergeArgs) -> Result<(), CliError> {
    let mut shards = Vec::with_capacity(a.files.len());
    let mut kind = None;
    for path in &a.files {
        let mut s = Shard::open(path)?;
        match s.first_byte()? {
            None => continue,
            Some(b) => {
                let k = match b {
                    b'[' => Kind::Json,
                    b'{' => Kind::JsonLines,
                    _ => Kind::Csv,
                };
                if *kind.get_or_insert(k) != k {
                    return Err(usage(format!(
                        "{}: not the same kind of output as {} (csv, json or jsonl)",
                        s.name,
                        a.files[0].display()
                    )));
                }
            }
        }
        shards.push(s);
    }
    let sink: Box<dyn Write> = match &a.out {
        None => Box::new(std::io::stdout().lock()),
        Some(p) => Box::new(
            File::create(p)
                .map_err(|e| usage(format!("--out {}: cannot create: {e}", p.display())))?,
        ),
    };
    let mut out = BufWriter::with_capacity(1 << 16, sink);
    match kind {
        None => {}
        Some(Kind::Csv) => csv(&mut shards, &mut out)?,
        Some(Kind::Json) => json(&mut shards, &mut out)?,
        Some(Kind::JsonLines) => {
            for s in &mut shards {
                std::io::copy(&mut s.reader, &mut out)
                    .map_err(|e| usage(format!("{}: cannot read: {e}", s.name)))?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The `#` lines and the header of a CSV shard.
fn csv_head(s: &mut Shard, line: &mut Vec<u8>) -> Result<Vec<u8>, CliError> {
    let mut head = Vec::new();
    while s.line(line)? {
        head.extend_from_slice(line);
        if !line.starts_with(b"#") {
            return Ok(head);
        }
    }
    Err(usage(format!("{}: no CSV header", s.name)))
}

/// Checks every header first (nothing is written for shards of different runs), then copies.
fn csv(shards: &mut [Shard], out: &mut impl Write) -> Result<(), CliError> {
    let mut line = Vec::new();
    let mut head = Vec::new();
    for (k, s) in shards.iter_mut().enumerate() {
        let h = csv_head(s, &mut line)?;
        if k == 0 {
            head = h;
        } else if h != head {
            return Err(usage(format!(
                "{}: its header differs from the first shard's: not a shard of the same run",
                s.name
            )));
        }
    }
    out.write_all(&head)?;
    for s in shards.iter_mut() {
        std::io::copy(&mut s.reader, out)
            .map_err(|e| usage(format!("{}: cannot read: {e}", s.name)))?;
    }
    Ok(())
}

/// Joins `[\n{…},\n{…}\n]\n` arrays (the `--format json` output, one object per line).
fn json(shards: &mut [Shard], out: &mut impl Write) -> Result<(), CliError> {
    let mut line = Vec::new();
    let mut count = 0usize;
    for s in shards.iter_mut() {
        let bad = |s: &Shard| usage(format!("{}: not a JSON array of cdpr output", s.name));
        s.line(&mut line)?;
        match line.as_slice() {
            b"[]\n" => continue,
            b"[\n" => {}
            _ => return Err(bad(s)),
        }
        let mut closed = false;
        while s.line(&mut line)? {
            if closed {
                return Err(bad(s));
            }
            if line == b"]\n" {
                closed = true;
                continue;
            }
            let object = line.strip_suffix(b"\n").unwrap_or(&line);
            let object = object.strip_suffix(b",").unwrap_or(object);
            out.write_all(if count == 0 { b"[\n" } else { b",\n" })?;
            out.write_all(object)?;
            count += 1;
        }
        if !closed {
            return Err(bad(s));
        }
    }
    out.write_all(if count == 0 { b"[]\n" } else { b"\n]\n" })?;
    Ok(())
}
