//! cargo-fuzz target: the robot-file loader (see checks/robot_toml.rs).
#![no_main]

include!("../checks/robot_toml.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| check_robot_toml(data));
