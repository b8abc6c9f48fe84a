//! cargo-fuzz target: the CLI's CSV reader (see checks/csv_rows.rs), compiled from the CLI's
//! own source files.
#![no_main]
#![allow(dead_code)]

#[path = "../../crates/cdpr-cli/src/error.rs"]
mod error;
#[path = "../../crates/cdpr-cli/src/input.rs"]
mod input;

use input::CsvRows;

include!("../checks/csv_rows.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| check_csv_rows(data));
