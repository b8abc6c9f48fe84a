// The stream-message check shared by the cargo-fuzz target `stream_message` and the stable
// replay test in crates/cdpr-cli/src/commands/stream/json_fuzz_tests.rs (included with
// `include!`; the includer brings `parse` into scope).

/// Any bytes give a message or an error, never a panic; an accepted message is finite and
/// has exactly the values serde_json reads from the same bytes (when serde_json reads them).
pub fn check_stream_message(data: &[u8]) {
    let Ok(msg) = parse(data) else {
        return;
    };
    assert!(msg.t.is_finite() && msg.pose.iter().all(|v| v.is_finite()));
    if let Ok(serde_json::Value::Object(map)) = serde_json::from_slice(data) {
        assert_eq!(map["seq"].as_u64(), Some(msg.seq), "{map:?}");
        assert_eq!(map["t"].as_f64(), Some(msg.t), "{map:?}");
        let pose: Vec<f64> = map["pose"]
            .as_array()
            .expect("pose array")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect();
        assert_eq!(pose, msg.pose, "{map:?}");
    }
}
