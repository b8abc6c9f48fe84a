//! Streaming CSV input: rows of named numeric columns, parsed one at a time so a file of any
//! size runs in constant memory. A bad row becomes a per-row error; a bad file (missing, no
//! header, missing column) is a usage error.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use crate::error::{usage, CliError};

/// One data row: the values of the requested columns, or the reason (naming the file and
/// line) the row cannot be used.
pub struct Row {
    /// Values in the order of the requested columns, or a message.
    pub values: Result<Vec<f64>, String>,
}

/// Reads the requested `columns` (plus any `optional` ones, NaN when absent) from a CSV file.
pub struct CsvRows {
    reader: csv::Reader<BufReader<File>>,
    index: Vec<Option<usize>>,
    names: Vec<String>,
    optional: usize,
    done: bool,
    file: String,
    // Bytes, not a `StringRecord`: only the used fields are checked for UTF-8.
    record: csv::ByteRecord,
}

impl CsvRows {
    /// Opens `path` and checks its header.
    pub fn open(path: &Path, columns: &[&str], optional: &[&str]) -> Result<CsvRows, CliError> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(|e| usage(format!("{file}: cannot open: {e}")))?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(BufReader::with_capacity(1 << 16, f));
        // Fields are trimmed here and per used field in `parse` (csv's own trimming would
        // trim every field of every row).
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| usage(format!("{file}: cannot read the header: {e}")))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        if header.is_empty() || header.iter().all(|h| h.is_empty()) {
            return Err(usage(format!(
                "{file}: empty file or header (expected columns {})",
                columns.join(",")
            )));
        }
        let mut index = Vec::new();
        let mut names = Vec::new();
        for &c in columns {
            let i = header.iter().position(|h| h == c).ok_or_else(|| {
                usage(format!(
                    "{file}: header has no column `{c}` (expected {}; found {})",
                    columns.join(","),
                    header.join(",")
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
            reader,
            index,
            names,
            optional: optional.len(),
            done: false,
            file,
            record: csv::ByteRecord::new(),
        })
    }

    /// The number of rows the iterator yields (one per record, bad ones included), without
    /// parsing them: a first pass over the file for `--shard`.
    pub fn count(mut self) -> usize {
        let mut n = 0;
        loop {
            match self.reader.read_byte_record(&mut self.record) {
                Ok(false) => return n,
                Ok(true) => n += 1,
                Err(e) => {
                    n += 1;
                    if matches!(e.kind(), csv::ErrorKind::Io(_)) {
                        return n;
                    }
                }
            }
        }
    }

    /// Whether the `k`-th optional column is in the header.
    pub fn has_optional(&self, k: usize) -> bool {
        let required = self.index.len() - self.optional;
        self.index.get(required + k).is_some_and(|i| i.is_some())
    }

    fn parse(&self) -> Result<Vec<f64>, String> {
        let mut out = Vec::with_capacity(self.index.len());
        for (k, idx) in self.index.iter().enumerate() {
            let Some(i) = *idx else {
                out.push(f64::NAN);
                continue;
            };
            let name = &self.names[k];
            let bytes = self.record.get(i).map(<[u8]>::trim_ascii).ok_or_else(|| {
                format!(
                    "column `{name}` is missing ({} fields in this row)",
                    self.record.len()
                )
            })?;
            let text = std::str::from_utf8(bytes).map_err(|_| {
                format!(
                    "column `{name}`: `{}` is not a number",
                    String::from_utf8_lossy(bytes)
                )
            })?;
            let v: f64 = text
                .parse()
                .map_err(|_| format!("column `{name}`: `{text}` is not a number"))?;
            if !v.is_finite() {
                return Err(format!("column `{name}`: `{text}` is not finite"));
            }
            out.push(v);
        }
        Ok(out)
    }
}

impl Iterator for CsvRows {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        if self.done {
            return None;
        }
        match self.reader.read_byte_record(&mut self.record) {
            Ok(false) => None,
            Ok(true) => {
                let line = self.record.position().map_or(0, |p| p.line());
                Some(Row {
                    values: self
                        .parse()
                        .map_err(|m| format!("{}: line {line}: {m}", self.file)),
                })
            }
            Err(e) => {
                let line = e.position().map_or(0, |p| p.line());
                let msg = format!("{}: line {line}: {e}", self.file);
                // A hard I/O error would repeat forever: stop after reporting it.
                if matches!(e.kind(), csv::ErrorKind::Io(_)) {
                    self.done = true;
                }
                Some(Row { values: Err(msg) })
            }
        }
    }
}
