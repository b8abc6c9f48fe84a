// The CSV-reader check shared by the cargo-fuzz target `csv_rows` and the stable replay
// test in crates/cdpr-cli/src/input_tests.rs (included with `include!`; the includer
// brings `CsvRows` into scope).

/// Any bytes give rows or a header error; every bad row is a short message naming the file
/// and line. Never a panic.
pub fn check_csv_rows(data: &[u8]) {
    const POSE: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
    if let Ok(rows) = CsvRows::from_reader(data, "fuzz.csv", &POSE, &["payload_kg"]) {
        for row in rows {
            match row.values {
                Ok(v) => assert_eq!(v.len(), 7),
                Err(m) => {
                    assert!(m.starts_with("fuzz.csv: line "), "{m}");
                    assert!(m.len() < 400, "message of {} bytes", m.len());
                }
            }
        }
    }
}
