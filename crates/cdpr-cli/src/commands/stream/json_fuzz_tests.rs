//! Fuzzing the stream message parser (issue 21): random and mutated messages never panic,
//! an accepted message has exactly the values `serde_json` reads from the same bytes, and
//! every well-formed message (any key order, whitespace, extra keys) is accepted. The
//! committed cargo-fuzz corpus replays here.

use proptest::prelude::*;

use super::parse;

include!("../../../../../fuzz/checks/stream_message.rs");

/// A well-formed message: the three keys in any order, random whitespace, extra keys with
/// nested values, numbers in any JSON spelling.
fn message() -> impl Strategy<Value = (String, u64, f64, [f64; 6])> {
    let ws = prop::sample::select(vec!["", " ", "\n", "\t", "  \r\n "]);
    let extra = prop::sample::select(vec![
        r#""note": "x\"y\\u00e9""#,
        r#""nested": {"a": [1, 2, {"b": null}], "c": true}"#,
        r#""e": -0.0e+0"#,
        r#""list": []"#,
    ]);
    (
        any::<u64>(),
        -1e9..1e9f64,
        prop::array::uniform6(-1e3..1e3f64),
        prop::collection::vec(ws, 8),
        prop::option::of(extra),
        0..6usize,
    )
        .prop_map(|(seq, t, pose, w, extra, order)| {
            let pose_text: Vec<String> = pose.iter().map(|v| format!("{v:e}")).collect();
            let mut fields = vec![
                format!("\"seq\"{}:{}{seq}", w[0], w[1]),
                format!("\"t\":{}{t:?}", w[2]),
                format!(
                    "\"pose\":{}[{}]",
                    w[3],
                    pose_text.join(&format!(",{}", w[4]))
                ),
            ];
            fields.rotate_left(order % 3);
            if order >= 3 {
                fields.swap(0, 1);
            }
            if let Some(e) = extra {
                fields.insert(order % 4, e.to_string());
            }
            let text = format!("{}{{{}{}}}{}", w[5], w[6], fields.join(","), w[7]);
            (text, seq, t, pose)
        })
}

/// Byte-level mutations of a well-formed message.
fn mutated() -> impl Strategy<Value = Vec<u8>> {
    (
        message(),
        prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0..3u8), 1..6),
    )
        .prop_map(|((text, ..), edits)| {
            let mut b = text.into_bytes();
            for (at, byte, kind) in edits {
                if b.is_empty() {
                    break;
                }
                let i = at.index(b.len());
                match kind {
                    0 => b[i] = byte,
                    1 => b.insert(i, byte),
                    _ => {
                        b.remove(i);
                    }
                }
            }
            b
        })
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
    fn well_formed_messages_are_read_exactly((text, seq, t, pose) in message()) {
        let msg = parse(text.as_bytes()).map_err(|f| {
            TestCaseError::fail(format!("{text}: {}", f.error))
        })?;
        prop_assert_eq!(msg.seq, seq);
        prop_assert_eq!(msg.t, t);
        prop_assert_eq!(msg.pose, pose);
        check_stream_message(text.as_bytes());
    }

    #[test]
    fn mutated_messages_never_panic(data in mutated()) {
        check_stream_message(&data);
    }

    #[test]
    fn random_bytes_never_panic(data in prop::collection::vec(any::<u8>(), 0..200)) {
        check_stream_message(&data);
    }
}

#[test]
fn the_fuzz_corpus_replays() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fuzz/corpus/stream_message"
    );
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("fuzz corpus is in the repository") {
        check_stream_message(&std::fs::read(entry.unwrap().path()).unwrap());
        n += 1;
    }
    assert!(n > 0, "empty corpus");
}
