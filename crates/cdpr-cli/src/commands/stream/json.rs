//! The wire format of `cdpr stream`: a hand-written parser for the fixed input schema
//! `{"seq": n, "t": seconds, "pose": [6 numbers]}` and a writer for the answers. Neither
//! allocates (the writer appends to a reused `String`), unlike a generic JSON library.
//!
//! The parser accepts any valid JSON object: unknown keys are skipped (whatever their value),
//! key order is free, whitespace anywhere. Keys are compared as written (a key spelled with
//! `\u` escapes is an unknown key).

use std::fmt::Write;

use cdpr::stream::{MessageError, MessageField, StreamAnswer, StreamMessage};

/// Nesting depth of skipped values beyond which the message is rejected.
const MAX_DEPTH: usize = 32;

/// A message that could not be used, with what could be read of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed {
    /// Why.
    pub error: MessageError,
    /// `seq`, if it was read before the error.
    pub seq: Option<u64>,
    /// `t`, if it was read before the error.
    pub t: Option<f64>,
}

/// Parses one message.
pub fn parse(bytes: &[u8]) -> Result<StreamMessage, Failed> {
    let mut p = Parser {
        s: bytes,
        i: 0,
        seq: None,
        t: None,
    };
    let fail = |p: &Parser, error| Failed {
        error,
        seq: p.seq,
        t: p.t,
    };
    if std::str::from_utf8(bytes).is_err() {
        return Err(fail(&p, MessageError::NotUtf8));
    }
    let pose = p.object().map_err(|e| fail(&p, e))?;
    let seq = p
        .seq
        .ok_or_else(|| fail(&p, MessageError::MissingField(MessageField::Seq)))?;
    let t =
        p.t.ok_or_else(|| fail(&p, MessageError::MissingField(MessageField::T)))?;
    let pose = pose.ok_or_else(|| fail(&p, MessageError::MissingField(MessageField::Pose)))?;
    Ok(StreamMessage { seq, t, pose })
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    seq: Option<u64>,
    t: Option<f64>,
}

impl<'a> Parser<'a> {
    fn syntax(&self) -> MessageError {
        MessageError::Syntax { offset: self.i }
    }

    fn ws(&mut self) {
        while self.i < self.s.len() && matches!(self.s[self.i], b' ' | b'\t' | b'\n' | b'\r') {
            self.i += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }

    fn expect(&mut self, c: u8) -> Result<(), MessageError> {
        if self.peek() == Some(c) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.syntax())
        }
    }

    /// The top-level object; returns the pose if present.
    fn object(&mut self) -> Result<Option<[f64; 6]>, MessageError> {
        self.expect(b'{')?;
        let mut pose = None;
        if self.peek() == Some(b'}') {
            self.i += 1;
        } else {
            loop {
                let key = self.string()?;
                self.expect(b':')?;
                match key {
                    b"seq" => {
                        if self.seq.is_some() {
                            return Err(MessageError::DuplicateField(MessageField::Seq));
                        }
                        self.seq = Some(self.seq_value()?);
                    }
                    b"t" => {
                        if self.t.is_some() {
                            return Err(MessageError::DuplicateField(MessageField::T));
                        }
                        self.t = Some(self.finite(MessageField::T)?);
                    }
                    b"pose" => {
                        if pose.is_some() {
                            return Err(MessageError::DuplicateField(MessageField::Pose));
                        }
                        pose = Some(self.pose()?);
                    }
                    _ => self.skip_value(0)?,
                }
                match self.peek() {
                    Some(b',') => self.i += 1,
                    Some(b'}') => {
                        self.i += 1;
                        break;
                    }
                    _ => return Err(self.syntax()),
                }
            }
        }
        if self.peek().is_some() {
            return Err(self.syntax());
        }
        Ok(pose)
    }

    /// A string's raw bytes (escapes validated, not decoded).
    fn string(&mut self) -> Result<&'a [u8], MessageError> {
        self.expect(b'"')?;
        let src: &'a [u8] = self.s;
        let start = self.i;
        while let Some(&c) = self.s.get(self.i) {
            match c {
                b'"' => {
                    self.i += 1;
                    return Ok(&src[start..self.i - 1]);
                }
                b'\\' => {
                    match self.s.get(self.i + 1) {
                        Some(b'"' | b'\\' | b'/' | b'b' | b'f' | b'n' | b'r' | b't') => self.i += 2,
                        Some(b'u') => {
                            let hex = self.s.get(self.i + 2..self.i + 6);
                            if !hex.is_some_and(|h| h.iter().all(u8::is_ascii_hexdigit)) {
                                return Err(self.syntax());
                            }
                            self.i += 6;
                        }
                        _ => return Err(self.syntax()),
                    };
                }
                0..=0x1f => return Err(self.syntax()),
                _ => self.i += 1,
            }
        }
        Err(self.syntax())
    }

    /// A JSON number token (grammar checked); `None` if the next value is not a number.
    fn number_token(&mut self) -> Result<Option<&str>, MessageError> {
        self.ws();
        let start = self.i;
        let s = self.s;
        let digits = |i: &mut usize| {
            let d0 = *i;
            while *i < s.len() && s[*i].is_ascii_digit() {
                *i += 1;
            }
            *i - d0
        };
        let mut i = self.i;
        if s.get(i) == Some(&b'-') {
            i += 1;
        }
        match s.get(i) {
            Some(b'0') => i += 1,
            Some(b'1'..=b'9') => {
                digits(&mut i);
            }
            _ if i == start => return Ok(None),
            _ => return Err(MessageError::Syntax { offset: i }),
        }
        if s.get(i) == Some(&b'.') {
            i += 1;
            if digits(&mut i) == 0 {
                return Err(MessageError::Syntax { offset: i });
            }
        }
        if matches!(s.get(i), Some(b'e' | b'E')) {
            i += 1;
            if matches!(s.get(i), Some(b'+' | b'-')) {
                i += 1;
            }
            if digits(&mut i) == 0 {
                return Err(MessageError::Syntax { offset: i });
            }
        }
        self.i = i;
        // The grammar above only admits ASCII.
        Ok(std::str::from_utf8(&s[start..i]).ok())
    }

    fn seq_value(&mut self) -> Result<u64, MessageError> {
        match self.number_token()? {
            Some(tok) => tok
                .parse::<u64>()
                .map_err(|_| MessageError::WrongType(MessageField::Seq)),
            None => {
                self.skip_value(0)?;
                Err(MessageError::WrongType(MessageField::Seq))
            }
        }
    }

    fn finite(&mut self, field: MessageField) -> Result<f64, MessageError> {
        match self.number_token()? {
            Some(tok) => match tok.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(MessageError::NotFinite(field)),
            },
            None => {
                self.skip_value(0)?;
                Err(MessageError::WrongType(field))
            }
        }
    }

    fn pose(&mut self) -> Result<[f64; 6], MessageError> {
        if self.peek() != Some(b'[') {
            self.skip_value(0)?;
            return Err(MessageError::WrongType(MessageField::Pose));
        }
        self.i += 1;
        let mut pose = [0.0; 6];
        let mut n = 0;
        let mut error = None;
        if self.peek() == Some(b']') {
            self.i += 1;
        } else {
            loop {
                match self.finite(MessageField::Pose) {
                    Ok(v) if n < 6 => pose[n] = v,
                    Ok(_) => {}
                    Err(e @ MessageError::Syntax { .. }) => return Err(e),
                    Err(e) => {
                        error.get_or_insert(e);
                    }
                }
                n += 1;
                match self.peek() {
                    Some(b',') => self.i += 1,
                    Some(b']') => {
                        self.i += 1;
                        break;
                    }
                    _ => return Err(self.syntax()),
                }
            }
        }
        if let Some(e) = error {
            return Err(e);
        }
        if n != 6 {
            return Err(MessageError::WrongLength { got: n });
        }
        Ok(pose)
    }

    fn literal(&mut self, word: &[u8]) -> Result<(), MessageError> {
        if self.s[self.i..].starts_with(word) {
            self.i += word.len();
            Ok(())
        } else {
            Err(self.syntax())
        }
    }

    fn skip_value(&mut self, depth: usize) -> Result<(), MessageError> {
        if depth > MAX_DEPTH {
            return Err(self.syntax());
        }
        match self.peek() {
            Some(b'"') => self.string().map(|_| ()),
            Some(b't') => self.literal(b"true"),
            Some(b'f') => self.literal(b"false"),
            Some(b'n') => self.literal(b"null"),
            Some(b'[') => {
                self.i += 1;
                if self.peek() == Some(b']') {
                    self.i += 1;
                    return Ok(());
                }
                loop {
                    self.skip_value(depth + 1)?;
                    match self.peek() {
                        Some(b',') => self.i += 1,
                        Some(b']') => {
                            self.i += 1;
                            return Ok(());
                        }
                        _ => return Err(self.syntax()),
                    }
                }
            }
            Some(b'{') => {
                self.i += 1;
                if self.peek() == Some(b'}') {
                    self.i += 1;
                    return Ok(());
                }
                loop {
                    self.string()?;
                    self.expect(b':')?;
                    self.skip_value(depth + 1)?;
                    match self.peek() {
                        Some(b',') => self.i += 1,
                        Some(b'}') => {
                            self.i += 1;
                            return Ok(());
                        }
                        _ => return Err(self.syntax()),
                    }
                }
            }
            _ => match self.number_token()? {
                Some(_) => Ok(()),
                None => Err(self.syntax()),
            },
        }
    }
}

/// Appends `s` to a JSON string body, escaping what JSON requires.
struct Escaped<'a>(&'a mut String);

impl Write for Escaped<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for c in s.chars() {
            match c {
                '"' => self.0.push_str("\\\""),
                '\\' => self.0.push_str("\\\\"),
                c if (c as u32) < 0x20 => write!(self.0, "\\u{:04x}", c as u32)?,
                c => self.0.push(c),
            }
        }
        Ok(())
    }
}

fn number(out: &mut String, v: f64) {
    if v.is_finite() {
        let _ = write!(out, "{v}");
    } else {
        out.push_str("null");
    }
}

fn array(out: &mut String, key: &str, v: &[f64]) {
    out.push_str(",\"");
    out.push_str(key);
    out.push_str("\":[");
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        number(out, *x);
    }
    out.push(']');
}

/// Appends one answer as a JSON object (no newline) to `out`:
/// `{"seq","t","status"[,"reason","detail"],"rate_limited","length_m","tension_n",
/// "sag_correction_m","compute_us"}`; unknown numbers are `null`.
pub fn write_answer(out: &mut String, a: &StreamAnswer) {
    out.push_str("{\"seq\":");
    match a.seq {
        Some(s) => {
            let _ = write!(out, "{s}");
        }
        None => out.push_str("null"),
    }
    out.push_str(",\"t\":");
    number(out, a.t);
    out.push_str(",\"status\":\"");
    out.push_str(a.status.name());
    out.push('"');
    if let Some(r) = &a.reason {
        out.push_str(",\"reason\":\"");
        out.push_str(r.code());
        out.push_str("\",\"detail\":\"");
        let _ = write!(Escaped(out), "{r}");
        out.push('"');
    }
    out.push_str(",\"rate_limited\":");
    out.push_str(if a.rate_limited { "true" } else { "false" });
    array(out, "length_m", &a.length_m);
    array(out, "tension_n", &a.tension_n);
    array(out, "sag_correction_m", &a.sag_correction_m);
    out.push_str(",\"compute_us\":");
    if a.compute_us.is_finite() {
        let _ = write!(out, "{:.3}", a.compute_us);
    } else {
        out.push_str("null");
    }
    out.push('}');
}

#[cfg(test)]
#[path = "json_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "json_fuzz_tests.rs"]
mod fuzz_tests;
