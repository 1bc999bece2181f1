//! Hostile input, fuzzed (issue 7): the model parser, the expression
//! grammar and the importer's OBJ and landmark readers take arbitrary and
//! mutated text and never panic, never hang, and answer each bad input
//! with an error that says what was wrong.
//!
//! proptest rather than `cargo fuzz`, so that the test command runs them on
//! the stable toolchain: `PDE_FACE_FUZZ_CASES` cases per target (see
//! [`cases`]; at 100 000 the whole file takes about 20 s optimised). Inputs that ever
//! failed are kept in `tests/hostile_input.proptest-regressions` and replayed
//! first; the seeds below are the corpus that the mutations start from.
#![cfg(not(target_arch = "wasm32"))]

use std::path::Path;

use pde_face::expr::{Expression, Name};
use pde_face::face::FaceModel;
use pde_face::import::{LandmarkSet, Scan};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

/// `PDE_FACE_FUZZ_CASES` (`tools/test.sh` sets 100 000 and runs this file
/// with `--profile fuzz`), else 5 000 so that a plain `cargo test` stays
/// quick; divided by `scale`.
fn cases(scale: u32) -> u32 {
    let base = std::env::var("PDE_FACE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(5_000u32);
    (base / scale).max(1)
}

fn config(scale: u32) -> Config {
    Config {
        cases: cases(scale),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..Config::default()
    }
}

const JAMES: &str = include_str!("../src/face/models/james/james.json");
const LANDMARKS: &str = include_str!("../src/face/models/james/james.landmarks.json");
const OBJ: &str = "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n\
                   vn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/4/1 3/3/1\n";

/// JSON-ish text: the tokens a parser meets, in any order, with junk.
fn jsonish() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("{".to_string()),
        Just("}".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just(",".to_string()),
        Just(":".to_string()),
        Just("\"format\"".to_string()),
        Just("\"pde-face-model\"".to_string()),
        Just("\"version\"".to_string()),
        Just("\"curves\"".to_string()),
        Just("\"z_mirror\"".to_string()),
        Just("\"groups\"".to_string()),
        Just("\"points\"".to_string()),
        Just("null".to_string()),
        Just("1e308".to_string()),
        Just("-1e999".to_string()),
        Just("NaN".to_string()),
        any::<f64>().prop_map(|x| x.to_string()),
        any::<u64>().prop_map(|x| x.to_string()),
        "[ -~]{0,6}",
        "\\PC{0,3}",
    ];
    prop::collection::vec(token, 0..40).prop_map(|t| t.concat())
}

/// `seed` with a slice replaced by `insert` (positions taken modulo its length, on char boundaries).
fn mutate(seed: &str, at: usize, cut: usize, insert: &str) -> String {
    let boundary = |mut i: usize| {
        i %= seed.len() + 1;
        while !seed.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = boundary(at);
    let end = boundary(start + cut).max(start);
    format!("{}{}{}", &seed[..start], insert, &seed[end..])
}

/// An error message worth showing: not empty, one line or a few.
fn says_why(message: &str) {
    assert!(!message.trim().is_empty() && message.len() < 2000, "a useless message: {message:?}");
}

#[test]
fn the_model_parser_refuses_junk_with_a_reason() {
    proptest!(config(1), |(text in jsonish())| {
        if let Err(e) = FaceModel::from_json(&text) {
            says_why(&e.to_string());
        }
    });
}

#[test]
fn the_model_parser_survives_a_mutated_model() {
    // Each case parses a whole 80 KB model: a tenth of the cases.
    proptest!(config(10), |(at in any::<usize>(), cut in 0usize..64, insert in jsonish())| {
        let text = mutate(JAMES, at, cut, &insert);
        match FaceModel::from_json(&text) {
            Ok(model) => prop_assert_eq!(model.curves().len(), 28),
            Err(e) => says_why(&e.to_string()),
        }
    });
}

#[test]
fn deep_nesting_and_huge_numbers_are_refused_not_overflowed() {
    let head = r#"{"format": "pde-face-model", "version": 1, "z_mirror": 0, "curves": "#;
    let deep = format!("{head}{}{}}}", "[".repeat(100_000), "]".repeat(100_000));
    // Refused where a number was due, long before the nesting could tell.
    let e = FaceModel::from_json(&deep).unwrap_err().to_string();
    assert!(e.contains("column 71"), "{e}");
    let huge = JAMES.replacen("\"z_mirror\": ", "\"z_mirror\": 1e999999999999, \"x\": ", 1);
    assert!(FaceModel::from_json(&huge).is_err());
}

/// Expression-ish text: real names, intensities, letters, separators, junk.
fn expressionish() -> impl Strategy<Value = String> {
    let names: Vec<&'static str> = Name::all().map(Name::as_str).collect();
    let item = prop_oneof![
        prop::sample::select(names),
        Just(":"),
        Just(","),
        Just(" "),
        Just("A"),
        Just("E"),
        Just("F"),
        Just("0.5"),
        Just("1"),
        Just("-0"),
        Just("NaN"),
        Just("inf"),
        Just("1e400"),
        Just("-left"),
        Just("ä"),
    ];
    let junk = "[ -~]{0,4}";
    prop::collection::vec(prop_oneof![item.prop_map(str::to_string), junk.prop_map(|s: String| s)], 0..24)
        .prop_map(|t| t.concat())
}

#[test]
fn the_expression_grammar_reads_back_what_it_writes_and_names_what_it_refuses() {
    proptest!(config(1), |(text in expressionish())| {
        match Expression::parse(&text) {
            Ok(state) => {
                let written = state.to_string();
                let again = Expression::parse(&written).expect("the written form parses");
                prop_assert_eq!(again.to_string(), written);
            }
            Err(e) => says_why(&e.to_string()),
        }
    });
}

#[test]
fn the_landmark_reader_refuses_junk_with_a_reason() {
    proptest!(config(1), |(text in jsonish())| {
        if let Err(e) = LandmarkSet::from_json(&text, "fuzz.json") {
            says_why(&e.to_string());
        }
    });
    proptest!(config(10), |(at in any::<usize>(), cut in 0usize..64, insert in jsonish())| {
        if let Err(e) = LandmarkSet::from_json(&mutate(LANDMARKS, at, cut, &insert), "fuzz.json") {
            says_why(&e.to_string());
        }
    });
}

/// OBJ-ish text: its statements with numbers and indices, fair and foul.
fn objish() -> impl Strategy<Value = String> {
    let number = prop_oneof![any::<f32>().prop_map(|x| x.to_string()), Just("nan".into()), Just("1e39".into())];
    let index = prop_oneof![
        (-5i64..10).prop_map(|i| i.to_string()),
        Just("4294967296".to_string()),
        Just("1000000000".to_string()),
        Just("-9223372036854775808".to_string()),
        Just("".to_string()),
    ];
    let corner = (index.clone(), index.clone(), index).prop_map(|(a, b, c)| format!("{a}/{b}/{c}"));
    let line = prop_oneof![
        prop::collection::vec(number.clone(), 0..5).prop_map(|v| format!("v {}", v.join(" "))),
        prop::collection::vec(number.clone(), 0..4).prop_map(|v| format!("vt {}", v.join(" "))),
        prop::collection::vec(number, 0..4).prop_map(|v| format!("vn {}", v.join(" "))),
        prop::collection::vec(corner, 0..6).prop_map(|v| format!("f {}", v.join(" "))),
        Just("o part".to_string()),
        Just("usemtl skin".to_string()),
        "[ -~]{0,12}",
    ];
    prop::collection::vec(line, 0..30).prop_map(|l| l.join("\n"))
}

#[test]
fn the_obj_reader_refuses_junk_with_a_reason() {
    let path = Path::new("/nonexistent/fuzz.obj");
    assert!(Scan::from_obj_text(OBJ.as_bytes(), path).is_ok(), "the seed reads");
    proptest!(config(1), |(text in objish())| {
        if let Err(e) = Scan::from_obj_text(text.as_bytes(), path) {
            says_why(&e.to_string());
        }
    });
    proptest!(config(10), |(at in any::<usize>(), cut in 0usize..16, insert in objish())| {
        if let Err(e) = Scan::from_obj_text(mutate(OBJ, at, cut, &insert).as_bytes(), path) {
            says_why(&e.to_string());
        }
    });
}

#[test]
fn an_obj_naming_a_billionth_vertex_is_refused_before_allocating_for_it() {
    let text = format!("{OBJ}f 1/1 2/2 1000000000/1000000000\n");
    let e = Scan::from_obj_text(text.as_bytes(), Path::new("big.obj")).unwrap_err().to_string();
    assert!(e.contains("big.obj") && e.contains("line 13: vertex index 1000000000 is not one of the file's 4"), "{e}");
    // Indices that overflow tobj's arithmetic (it panicked on these).
    for corner in ["1/4611686018427387904/1", "1/1/-9223372036854775808", "2/-5/1"] {
        let text = format!("{OBJ}f 1/1/1 2/2/1 {corner}\n");
        assert!(Scan::from_obj_text(text.as_bytes(), Path::new("x.obj")).is_err(), "{corner}");
    }
    // A relative index counts back from the elements before its line, not from the file's total.
    let early = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-3 2/1 3/1\nvt 1 1\nvt 1 0\n";
    assert!(Scan::from_obj_text(early.as_bytes(), Path::new("x.obj")).is_err());
}
