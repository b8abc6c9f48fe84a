//! Parser/writer tests, and the allocation count of the CLI's hot loop (parse → controller
//! step → write) with a per-thread counting global allocator (test builds only).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use cdpr::cable::CableModel;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::stream::{
    MessageError, MessageField, StreamAnswer, StreamController, StreamSettings, StreamStatus,
};

use super::{parse, write_answer, Failed};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn err(s: &str) -> Failed {
    parse(s.as_bytes()).expect_err(s)
}

#[test]
fn parses_the_schema_in_any_order_with_unknown_keys() {
    let m = parse(br#"{"seq": 7, "t": 0.25, "pose": [0.1, -0.2, 1e0, 0, 0, -0.01]}"#).unwrap();
    assert_eq!(m.seq, 7);
    assert_eq!(m.t, 0.25);
    assert_eq!(m.pose, [0.1, -0.2, 1.0, 0.0, 0.0, -0.01]);
    let m = parse(
        br#" { "pose":[0,0,1,0,0,0], "extra": {"a": [1, {"b": null}], "s": "x\"y\u00e9"},
             "t": 3, "ok": true, "seq": 18446744073709551615 } "#,
    )
    .unwrap();
    assert_eq!(m.seq, u64::MAX);
    assert_eq!(m.t, 3.0);
}

#[test]
fn rejects_bad_messages_with_the_reason() {
    use MessageError::*;
    use MessageField::*;
    let cases: &[(&str, MessageError)] = &[
        ("", Syntax { offset: 0 }),
        ("not json", Syntax { offset: 0 }),
        ("[1,2]", Syntax { offset: 0 }),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,1,0,0,0]"#,
            Syntax { offset: 42 },
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,1,0,0,0]} x"#,
            Syntax { offset: 44 },
        ),
        (
            r#"{"seq": 1, "t": NaN, "pose": [0,0,1,0,0,0]}"#,
            Syntax { offset: 16 },
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,1,0,0,01]}"#,
            Syntax { offset: 41 },
        ),
        (r#"{"t": 0.1, "pose": [0,0,1,0,0,0]}"#, MissingField(Seq)),
        (r#"{"seq": 1, "pose": [0,0,1,0,0,0]}"#, MissingField(T)),
        (r#"{"seq": 1, "t": 0.1}"#, MissingField(Pose)),
        (r#"{"seq": 1, "seq": 2, "t": 0.1}"#, DuplicateField(Seq)),
        (
            r#"{"seq": 1.5, "t": 0.1, "pose": [0,0,1,0,0,0]}"#,
            WrongType(Seq),
        ),
        (
            r#"{"seq": -1, "t": 0.1, "pose": [0,0,1,0,0,0]}"#,
            WrongType(Seq),
        ),
        (
            r#"{"seq": "1", "t": 0.1, "pose": [0,0,1,0,0,0]}"#,
            WrongType(Seq),
        ),
        (
            r#"{"seq": 1, "t": null, "pose": [0,0,1,0,0,0]}"#,
            WrongType(T),
        ),
        (
            r#"{"seq": 1, "t": 1e400, "pose": [0,0,1,0,0,0]}"#,
            NotFinite(T),
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,1,0,0]}"#,
            WrongLength { got: 5 },
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,1,0,0,0,0]}"#,
            WrongLength { got: 7 },
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": []}"#,
            WrongLength { got: 0 },
        ),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,"1",0,0,0]}"#,
            WrongType(Pose),
        ),
        (r#"{"seq": 1, "t": 0.1, "pose": 5}"#, WrongType(Pose)),
        (
            r#"{"seq": 1, "t": 0.1, "pose": [0,0,-1e999,0,0,0]}"#,
            NotFinite(Pose),
        ),
    ];
    for (text, want) in cases {
        assert_eq!(err(text).error, *want, "{text}");
    }
    assert_eq!(parse(b"{\"seq\":1,\xff}").unwrap_err().error, NotUtf8);
    // What was read before the error is kept for the answer.
    let f = err(r#"{"seq": 9, "t": 0.5, "pose": [1]}"#);
    assert_eq!((f.seq, f.t), (Some(9), Some(0.5)));
    // Huge but finite numbers parse; the controller's pose limits reject them.
    let m = parse(br#"{"seq": 1, "t": 0.1, "pose": [1e300,0,1,0,0,0]}"#).unwrap();
    assert_eq!(m.pose[0], 1e300);
}

fn controller() -> StreamController {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let ik = PipelineSettings {
        tension: Default::default(),
        cable: CableModel::Catenary,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        load: Default::default(),
        warm_start: true,
        surrogate: None,
    };
    StreamController::new(&robot, ik, StreamSettings::default())
}

#[test]
fn answers_are_json_with_the_documented_keys() {
    let mut ctl = controller();
    let mut a = StreamAnswer::with_capacity(8);
    let m = parse(br#"{"seq": 3, "t": 0.5, "pose": [0,0,1,0,0,0]}"#).unwrap();
    ctl.step(&m, &mut a);
    a.compute_us = 12.5;
    let mut s = String::new();
    write_answer(&mut s, &a);
    let v: serde_json::Value = serde_json::from_str(&s).unwrap();
    assert_eq!(v["seq"], 3);
    assert_eq!(v["t"], 0.5);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["rate_limited"], false);
    assert_eq!(v["compute_us"], 12.5);
    assert!(v.get("reason").is_none());
    for key in ["length_m", "tension_n", "sag_correction_m"] {
        let arr = v[key].as_array().unwrap();
        assert_eq!(arr.len(), 8);
        for (x, y) in arr.iter().zip(match key {
            "length_m" => &a.length_m,
            "tension_n" => &a.tension_n,
            _ => &a.sag_correction_m,
        }) {
            // Rust writes the shortest round-trip decimal; serde_json's default float parser
            // is not correctly rounded in the last bit, hence the tolerance.
            let x = x.as_f64().unwrap();
            assert!((x - y).abs() <= 1e-15 * y.abs(), "{key}: {x} vs {y}");
        }
    }
    let f = err(r#"{"t": 0.7, "pose": [0,0,1,0,0,0]}"#);
    ctl.reject(f.seq, f.t, f.error, &mut a);
    s.clear();
    write_answer(&mut s, &a);
    let v: serde_json::Value = serde_json::from_str(&s).unwrap();
    assert_eq!(v["seq"], serde_json::Value::Null);
    assert_eq!(v["t"], 0.7);
    assert_eq!(v["status"], "error");
    assert_eq!(v["reason"], "missing_field");
    assert_eq!(v["detail"], "missing field `seq`");
    assert_eq!(v["compute_us"], serde_json::Value::Null);
    assert_eq!(v["length_m"].as_array().unwrap().len(), 8);
}

#[test]
fn parse_step_write_allocates_nothing_after_the_first_message() {
    let mut ctl = controller();
    let mut a = StreamAnswer::with_capacity(8);
    let mut line = String::with_capacity(512);
    let mut out = String::with_capacity(1024);
    let mut step = |k: usize, line: &mut String, out: &mut String| {
        use std::fmt::Write;
        let ang = k as f64 * 0.01;
        line.clear();
        let _ = write!(
            line,
            r#"{{"seq": {k}, "t": {}, "pose": [{}, {}, 1.0, 0.0, 0.0, 0.0]}}"#,
            0.005 * k as f64,
            0.6 * ang.cos(),
            0.6 * ang.sin()
        );
        if k % 10 == 7 {
            line.push_str(" trailing garbage");
        }
        match parse(line.as_bytes()) {
            Ok(m) => ctl.step(&m, &mut a),
            Err(f) => ctl.reject(f.seq, f.t, f.error, &mut a),
        }
        a.compute_us = 1.0;
        out.clear();
        write_answer(out, &a);
        a.status
    };
    assert_eq!(step(0, &mut line, &mut out), StreamStatus::Ok);
    let before = ALLOCATIONS.with(|c| c.get());
    let mut errors = 0;
    for k in 1..=500 {
        errors += usize::from(step(k, &mut line, &mut out) == StreamStatus::Error);
    }
    assert_eq!(errors, 50);
    assert_eq!(ALLOCATIONS.with(|c| c.get()) - before, 0);
}
