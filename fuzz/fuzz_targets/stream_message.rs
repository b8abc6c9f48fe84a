//! cargo-fuzz target: the `cdpr stream` message parser (see checks/stream_message.rs),
//! compiled from the CLI's own source file.
#![no_main]
#![allow(dead_code)]

#[path = "../../crates/cdpr-cli/src/commands/stream/json.rs"]
mod json;

use json::parse;

include!("../checks/stream_message.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| check_stream_message(data));
