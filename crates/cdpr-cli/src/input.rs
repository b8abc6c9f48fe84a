//! Streaming CSV input: rows of named numeric columns, parsed one line at a time so a file of
//! any size runs in constant memory. A bad row becomes a per-row error; a bad file (missing,
//! no header, missing column) is a usage error.
//!
//! The format is the numeric subset of CSV: one record per line (a quote never spans lines,
//! so an unterminated quote spoils its own row and no other), fields separated by commas and
//! optionally wrapped in double quotes, surrounding spaces ignored, `#` at the start of a
//! line makes it a comment, empty lines are skipped, a UTF-8 byte-order mark before the
//! header is ignored. Every row must have as many fields as the header. A line longer than
//! [`MAX_LINE_BYTES`] is an error row (read past, never held in memory).

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use cdpr::error::clip;

use crate::error::{usage, CliError};

/// The longest line read, bytes (1 MiB: thousands of numbers). Longer lines are error rows.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// One data row: the values of the requested columns, or the reason (naming the file and
/// line) the row cannot be used.
pub struct Row {
    /// Values in the order of the requested columns, or a message.
    pub values: Result<Vec<f64>, String>,
}

/// Reads the requested `columns` (plus any `optional` ones, NaN when absent) from a CSV file.
pub struct CsvRows<R = File> {
    lines: Lines<R>,
    index: Vec<Option<usize>>,
    names: Vec<String>,
    optional: usize,
    header_len: usize,
    file: String,
    fields: Vec<(usize, usize)>,
}

impl CsvRows<File> {
    /// Opens `path` and checks its header.
    pub fn open(path: &Path, columns: &[&str], optional: &[&str]) -> Result<CsvRows, CliError> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(|e| usage(format!("{file}: cannot open: {e}")))?;
        CsvRows::from_reader(f, &file, columns, optional)
    }
}

impl<R: Read> CsvRows<R> {
    /// Reads from `reader`; `file` names the source in messages. Checks the header.
    pub fn from_reader(
        reader: R,
        file: &str,
        columns: &[&str],
        optional: &[&str],
    ) -> Result<CsvRows<R>, CliError> {
        let file = file.to_string();
        let mut lines = Lines {
            reader: BufReader::with_capacity(1 << 16, reader),
            line: Vec::new(),
            number: 0,
            done: false,
        };
        let mut fields = Vec::new();
        let empty = || {
            usage(format!(
                "{file}: empty file or header (expected columns {})",
                columns.join(",")
            ))
        };
        let header: Vec<String> = match lines.next_record() {
            None => return Err(empty()),
            Some(Err(e)) => {
                return Err(usage(format!(
                    "{file}: line {}: cannot read the header: {e}",
                    lines.number
                )))
            }
            Some(Ok(())) => {
                let text = lines
                    .line
                    .strip_prefix("\u{feff}".as_bytes())
                    .unwrap_or(&lines.line);
                let offset = lines.line.len() - text.len();
                split_fields(text, &mut fields)
                    .map_err(|e| usage(format!("{file}: line {}: header: {e}", lines.number)))?;
                fields
                    .iter()
                    .map(|&(a, b)| {
                        let bytes = &lines.line[offset + a..offset + b];
                        String::from_utf8_lossy(bytes).trim().to_string()
                    })
                    .collect()
            }
        };
        if header.iter().all(|h| h.is_empty()) {
            return Err(empty());
        }
        let mut index = Vec::new();
        let mut names = Vec::new();
        for &c in columns {
            let i = header.iter().position(|h| h == c).ok_or_else(|| {
                usage(format!(
                    "{file}: header has no column `{c}` (expected {}; found {})",
                    columns.join(","),
                    clip(&header.join(","))
                ))
            })?;
            index.push(Some(i));
            names.push(c.to_string());
        }
        for &c in optional {
            index.push(header.iter().position(|h| h == c));
            names.push(c.to_string());
        }
        Ok(CsvRows {
            lines,
            index,
            names,
            optional: optional.len(),
            header_len: header.len(),
            file,
            fields,
        })
    }

    /// The number of rows the iterator yields (one per record, bad ones included), without
    /// parsing them: a first pass over the file for `--shard`.
    pub fn count(mut self) -> usize {
        let mut n = 0;
        while self.lines.next_record().is_some() {
            n += 1;
        }
        n
    }

    /// Whether the `k`-th optional column is in the header.
    pub fn has_optional(&self, k: usize) -> bool {
        let required = self.index.len() - self.optional;
        self.index.get(required + k).is_some_and(|i| i.is_some())
    }

    /// The requested values of the current line.
    fn parse(&mut self) -> Result<Vec<f64>, String> {
        let line = &self.lines.line;
        split_fields(line, &mut self.fields)?;
        let got = self.fields.len();
        let count_error = || format!("{got} fields, but the header has {}", self.header_len);
        if got > self.header_len {
            return Err(count_error());
        }
        let mut out = Vec::with_capacity(self.index.len());
        for (k, idx) in self.index.iter().enumerate() {
            let Some(i) = *idx else {
                out.push(f64::NAN);
                continue;
            };
            let name = &self.names[k];
            let &(a, b) = self
                .fields
                .get(i)
                .ok_or_else(|| format!("column `{name}` is missing ({got} fields in this row)"))?;
            let bytes = line[a..b].trim_ascii();
            let text = std::str::from_utf8(bytes).map_err(|_| {
                format!(
                    "column `{name}`: `{}` is not a number",
                    clip(&String::from_utf8_lossy(bytes))
                )
            })?;
            let v: f64 = text
                .parse()
                .map_err(|_| format!("column `{name}`: `{}` is not a number", clip(text)))?;
            if !v.is_finite() {
                return Err(format!("column `{name}`: `{}` is not finite", clip(text)));
            }
            out.push(v);
        }
        if got < self.header_len {
            return Err(count_error());
        }
        Ok(out)
    }
}

impl<R: Read> Iterator for CsvRows<R> {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        let read = self.lines.next_record()?;
        let line = self.lines.number;
        let values = read.and_then(|()| self.parse());
        Some(Row {
            values: values.map_err(|m| format!("{}: line {line}: {m}", self.file)),
        })
    }
}

/// The lines of a reader, each at most [`MAX_LINE_BYTES`] long, without their line ending.
struct Lines<R> {
    reader: BufReader<R>,
    line: Vec<u8>,
    /// 1-based number of the line in `line`.
    number: usize,
    done: bool,
}

impl<R: Read> Lines<R> {
    /// The next line that is neither empty nor a comment, into `self.line`; `Err` for a line
    /// that is too long or a read error (after which the input ends).
    fn next_record(&mut self) -> Option<Result<(), String>> {
        loop {
            if self.done {
                return None;
            }
            let read = self.read_line();
            match read {
                Ok(false) => {
                    self.done = true;
                    return None;
                }
                Ok(true) => {
                    if self.line.is_empty() || self.line[0] == b'#' {
                        continue;
                    }
                    return Some(Ok(()));
                }
                Err(e) => return Some(Err(e)),
            }
        }
    }

    /// Reads one line (`false` at the end of the input). A line longer than the limit is
    /// consumed up to its end and reported.
    fn read_line(&mut self) -> Result<bool, String> {
        self.line.clear();
        let mut any = false;
        let mut too_long = false;
        loop {
            let buf = match self.reader.fill_buf() {
                Ok(b) => b,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.done = true;
                    self.number += 1;
                    return Err(format!("cannot read: {e}"));
                }
            };
            if buf.is_empty() {
                break;
            }
            any = true;
            let (chunk, used, end) = match buf.iter().position(|&c| c == b'\n') {
                Some(k) => (&buf[..k], k + 1, true),
                None => (buf, buf.len(), false),
            };
            if !too_long {
                if self.line.len() + chunk.len() > MAX_LINE_BYTES {
                    too_long = true;
                    self.line.clear();
                } else {
                    self.line.extend_from_slice(chunk);
                }
            }
            self.reader.consume(used);
            if end {
                break;
            }
        }
        if !any {
            return Ok(false);
        }
        self.number += 1;
        if too_long {
            return Err(format!("line longer than {MAX_LINE_BYTES} bytes"));
        }
        if self.line.last() == Some(&b'\r') {
            self.line.pop();
        }
        Ok(true)
    }
}

/// Splits one line into field ranges (quotes removed, spaces kept: callers trim).
fn split_fields(line: &[u8], fields: &mut Vec<(usize, usize)>) -> Result<(), String> {
    fields.clear();
    let n = line.len();
    let mut i = 0;
    loop {
        let mut j = i;
        while j < n && matches!(line[j], b' ' | b'\t') {
            j += 1;
        }
        if j < n && line[j] == b'"' {
            // Quoted: up to the closing quote (`""` is a quote inside the field).
            let start = j + 1;
            let mut k = start;
            let end = loop {
                match line[k..].iter().position(|&c| c == b'"') {
                    None => {
                        return Err(format!(
                            "field {}: unterminated quote `{}`",
                            fields.len() + 1,
                            clip(&String::from_utf8_lossy(&line[j..]))
                        ))
                    }
                    Some(p) if line.get(k + p + 1) == Some(&b'"') => k += p + 2,
                    Some(p) => break k + p,
                }
            };
            fields.push((start, end));
            let mut after = end + 1;
            while after < n && matches!(line[after], b' ' | b'\t') {
                after += 1;
            }
            match line.get(after) {
                None => return Ok(()),
                Some(b',') => i = after + 1,
                Some(_) => {
                    return Err(format!(
                        "field {}: text after the closing quote",
                        fields.len()
                    ))
                }
            }
        } else {
            match line[i..].iter().position(|&c| c == b',') {
                Some(p) => {
                    fields.push((i, i + p));
                    i += p + 1;
                }
                None => {
                    fields.push((i, n));
                    return Ok(());
                }
            }
        }
    }
}

#[cfg(test)]
#[path = "input_tests.rs"]
mod tests;
