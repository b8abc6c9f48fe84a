//! The CSV reader on in-memory input: the issue-21 findings (extra fields, unterminated
//! quotes, huge fields echoed), the CSV niceties it keeps, and fuzzing (random bytes never
//! panic; the committed fuzz corpus replays).

use super::*;
use cdpr::error::ECHO_CHARS;
use proptest::prelude::*;

const POSE: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

fn rows(text: &[u8]) -> Vec<Result<Vec<f64>, String>> {
    CsvRows::from_reader(text, "t.csv", &POSE, &[])
        .expect("header")
        .map(|r| r.values)
        .collect()
}

#[test]
fn extra_fields_make_a_row_error() {
    let r = rows(b"x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0,0,1,0,0,0,7\n0,0,1,0,0,0\n");
    assert_eq!(r.len(), 3);
    assert!(r[0].is_ok() && r[2].is_ok());
    let e = r[1].as_ref().unwrap_err();
    assert!(
        e.contains("line 3") && e.contains("7 fields, but the header has 6"),
        "{e}"
    );
}

#[test]
fn short_rows_name_the_missing_column_or_the_count() {
    let r = rows(b"x,y,z,rx,ry,rz,label\n0,0,1\n0,0,1,0,0,0\n");
    assert!(r[0]
        .as_ref()
        .unwrap_err()
        .contains("column `rx` is missing"));
    let e = r[1].as_ref().unwrap_err();
    assert!(e.contains("6 fields, but the header has 7"), "{e}");
}

#[test]
fn an_unterminated_quote_spoils_only_its_own_row() {
    let r = rows(b"x,y,z,rx,ry,rz\n0,0,\"1,0,0,0\n0.1,0,1,0,0,0\n0.2,0,1,0,0,0\n");
    assert_eq!(r.len(), 3, "{r:?}");
    let e = r[0].as_ref().unwrap_err();
    assert!(
        e.contains("line 2") && e.contains("unterminated quote"),
        "{e}"
    );
    assert_eq!(r[1].as_ref().unwrap()[0], 0.1);
    assert_eq!(r[2].as_ref().unwrap()[0], 0.2);
}

#[test]
fn a_huge_bad_field_is_echoed_cut_with_an_ellipsis() {
    let mut text = b"x,y,z,rx,ry,rz\n0,0,".to_vec();
    text.extend(std::iter::repeat_n(b'a', 1_000_000));
    text.extend(b",0,0,0\n");
    let r = rows(&text);
    let e = r[0].as_ref().unwrap_err();
    assert!(e.len() < 200, "{} bytes", e.len());
    assert!(e.contains(&format!("`{}…`", "a".repeat(ECHO_CHARS))), "{e}");
}

#[test]
fn an_overlong_line_is_one_error_row_and_reading_goes_on() {
    let mut text = b"x,y,z,rx,ry,rz\n".to_vec();
    text.extend(std::iter::repeat_n(b'1', MAX_LINE_BYTES + 10));
    text.extend(b"\n0,0,1,0,0,0\n");
    let r = rows(&text);
    assert_eq!(r.len(), 2);
    assert!(r[0].as_ref().unwrap_err().contains("longer than"));
    assert!(r[1].is_ok());
}

#[test]
fn quotes_spaces_comments_crlf_and_bom_are_read() {
    let text = "\u{feff}\"x\", y ,z,rx,ry,rz\r\n# a comment\r\n\r\n\"1.5\", 2 ,3,0,0,\" 0 \"\r\n";
    let r = rows(text.as_bytes());
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].as_ref().unwrap(), &vec![1.5, 2.0, 3.0, 0.0, 0.0, 0.0]);
}

#[test]
fn a_quoted_comma_stays_inside_its_field() {
    let r = rows(b"x,y,z,rx,ry,rz,label\n0,0,1,0,0,0,\"a, b\"\n");
    assert!(r[0].is_ok(), "{r:?}");
}

#[test]
fn text_after_a_closing_quote_is_an_error() {
    let r = rows(b"x,y,z,rx,ry,rz\n\"1\"2,0,1,0,0,0\n");
    assert!(r[0]
        .as_ref()
        .unwrap_err()
        .contains("after the closing quote"));
}

#[test]
fn header_problems_are_usage_errors() {
    let open = |t: &[u8]| CsvRows::from_reader(t, "t.csv", &POSE, &[]).map(|_| ());
    assert!(open(b"").is_err());
    assert!(open(b"# only a comment\n").is_err());
    assert!(open(b"x,y,z\n").is_err());
    assert!(open(b"\"x,y,z,rx,ry,rz\n").is_err());
    let long = format!("{}\n", "q".repeat(1000));
    let Err(CliError::Usage(m)) = open(long.as_bytes()) else {
        panic!("not a usage error")
    };
    assert!(m.len() < 300, "header echoed whole: {} bytes", m.len());
}

include!("../../../fuzz/checks/csv_rows.rs");

/// Line-structured random input built from CSV-ish pieces (random bytes alone rarely get
/// past the header).
fn csvish() -> impl Strategy<Value = Vec<u8>> {
    let piece = prop_oneof![
        Just(b",".to_vec()),
        Just(b"\n".to_vec()),
        Just(b"\r\n".to_vec()),
        Just(b"\"".to_vec()),
        Just(b"#".to_vec()),
        Just(b" ".to_vec()),
        Just("\u{feff}".as_bytes().to_vec()),
        Just(b"nan".to_vec()),
        Just(b"1e309".to_vec()),
        Just(b"-0.5".to_vec()),
        Just(b"x,y,z,rx,ry,rz".to_vec()),
        Just(b"payload_kg".to_vec()),
        prop::collection::vec(any::<u8>(), 0..8),
        (-1e3..1e3f64).prop_map(|v| v.to_string().into_bytes()),
    ];
    prop::collection::vec(piece, 0..60).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 3000,
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_csv_never_panics(data in csvish()) {
        check_csv_rows(&data);
    }

    #[test]
    fn random_bytes_never_panic(data in prop::collection::vec(any::<u8>(), 0..300)) {
        check_csv_rows(&data);
    }
}

#[test]
fn the_fuzz_corpus_replays() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fuzz/corpus/csv_rows");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("fuzz corpus is in the repository") {
        let data = std::fs::read(entry.unwrap().path()).unwrap();
        check_csv_rows(&data);
        n += 1;
    }
    assert!(n > 0, "empty corpus");
}

#[test]
fn count_matches_the_rows_the_iterator_yields() {
    let mut text = b"x,y,z,rx,ry,rz\n0,0,1,0,0,0\n# c\n\n0,0,\"1\n1,2\n".to_vec();
    text.extend(std::iter::repeat_n(b'1', MAX_LINE_BYTES + 1));
    text.extend(b"\n0,0,1,0,0,0");
    let open = || CsvRows::from_reader(&text[..], "t.csv", &POSE, &[]).unwrap();
    assert_eq!(open().count(), 5);
    assert_eq!(open().fold(0, |n, _row| n + 1), 5);
}
