//! A small hand-written JSON writer for the per-row hot path (`ik --format jsonl`): the same
//! bytes serde_json writes (floats in shortest round-trip form by the same `zmij` routine,
//! non-finite floats as `null`, strings escaped by serde_json itself when they need it),
//! without the serializer machinery or a `String` per row.

/// The JSON keys (each with its leading comma) of a cable's numbers, in the order of
/// `cdpr::pipeline::CableReport::FIELDS` (tested).
pub const CABLE_KEYS: [&[u8]; 8] = [
    b",\"chord_m\":",
    b",\"length_m\":",
    b",\"arc_length_m\":",
    b",\"sag_correction_m\":",
    b",\"elongation_m\":",
    b",\"max_deflection_m\":",
    b",\"tension_n\":",
    b",\"tension_anchor_n\":",
];

/// Appends `v` as serde_json writes an `f64`.
#[inline]
pub fn f64(buf: &mut Vec<u8>, v: f64) {
    push_text(buf, text(&mut zmij::Buffer::new(), v));
}

/// Appends `keys[k]` and then `values[k]` (as [`f64`] writes it) for each `k`. All `N`
/// numbers are formatted before the first is copied: the `N` formatting calls overlap, and
/// no copy waits on the formatter's stores still in flight (the copy that follows each call
/// in [`f64`] does, for a large share of its time).
#[inline]
pub fn keyed_f64s<const N: usize>(buf: &mut Vec<u8>, keys: [&[u8]; N], values: [f64; N]) {
    let mut scratch: [zmij::Buffer; N] = std::array::from_fn(|_| zmij::Buffer::new());
    let mut texts: [&[u8]; N] = [&[]; N];
    let mut previous: Option<(u64, &[u8])> = None;
    for ((t, b), &v) in texts.iter_mut().zip(&mut scratch).zip(&values) {
        // A number equal to the one before (an inextensible cable's arc length and length)
        // reuses its text.
        *t = match previous {
            Some((bits, same)) if bits == v.to_bits() => same,
            _ => text(b, v),
        };
        previous = Some((v.to_bits(), *t));
    }
    for (k, t) in keys.iter().zip(texts) {
        buf.extend_from_slice(k);
        push_text(buf, t);
    }
}

/// The JSON text of `v`: `null` if not finite, else the shortest round-trip form.
#[inline]
fn text(scratch: &mut zmij::Buffer, v: f64) -> &[u8] {
    if !v.is_finite() {
        b"null"
    } else if v == 0.0 {
        if v.is_sign_negative() {
            b"-0.0"
        } else {
            b"0.0"
        }
    } else {
        scratch.format_finite(v).as_bytes()
    }
}

/// Appends a number's text (at most [`MAX_F64_LEN`] bytes) in fixed-size 8-byte moves
/// instead of a `memcpy` call of `s.len()` bytes (at 70-odd numbers a row, that call was a
/// tenth of the batch time).
#[inline]
fn push_text(buf: &mut Vec<u8>, s: &[u8]) {
    let (n, at) = (s.len(), buf.len());
    buf.resize(at + MAX_F64_LEN, 0);
    let dst = &mut buf[at..at + MAX_F64_LEN];
    if n >= 8 {
        dst[..8].copy_from_slice(&s[..8]);
        if n > 16 {
            dst[8..16].copy_from_slice(&s[8..16]);
        }
        dst[n - 8..n].copy_from_slice(&s[n - 8..]);
    } else {
        dst[..n].copy_from_slice(s);
    }
    buf.truncate(at + n);
}

/// The longest text `zmij` writes for an `f64` (`-2.2250738585072014e-308`: 24 bytes).
const MAX_F64_LEN: usize = 24;

/// Appends an integer.
#[inline]
pub fn usize(buf: &mut Vec<u8>, v: usize) {
    buf.extend_from_slice(itoa::Buffer::new().format(v).as_bytes());
}

/// Appends a JSON string (quoted, escaped as serde_json does).
pub fn str(buf: &mut Vec<u8>, s: &str) {
    if s.bytes().all(|b| b >= 0x20 && b != b'"' && b != b'\\') {
        buf.push(b'"');
        buf.extend_from_slice(s.as_bytes());
        buf.push(b'"');
    } else {
        // Writing into a Vec cannot fail.
        let _ = serde_json::to_writer(&mut *buf, s);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn cable_keys_are_the_report_fields() {
        for (k, f) in super::CABLE_KEYS
            .iter()
            .zip(cdpr::pipeline::CableReport::FIELDS)
        {
            assert_eq!(*k, format!(",\"{f}\":").as_bytes());
        }
    }

    #[test]
    fn same_bytes_as_serde_json() {
        let floats = [
            0.0,
            -0.0,
            1.0,
            -1.5,
            1e-7,
            1.0e300,
            123456.789,
            0.1 + 0.2,
            5e-324,
            f64::MAX,
        ];
        for v in floats {
            let mut b = Vec::new();
            super::f64(&mut b, v);
            assert_eq!(
                String::from_utf8(b).unwrap(),
                serde_json::to_string(&v).unwrap()
            );
        }
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut b = Vec::new();
            super::f64(&mut b, v);
            assert_eq!(b, b"null");
        }
        for s in ["ok", "a \"quoted\"\nline\t\\ é ✓", "\u{1}"] {
            let mut b = Vec::new();
            super::str(&mut b, s);
            assert_eq!(
                String::from_utf8(b).unwrap(),
                serde_json::to_string(s).unwrap()
            );
        }
        let mut b = Vec::new();
        super::usize(&mut b, 12345);
        assert_eq!(b, b"12345");
    }
}
