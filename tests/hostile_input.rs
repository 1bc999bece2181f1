//! Hostile input, fuzzed (issues 7 and 17): the model parser, the
//! expression grammar and the importer's OBJ and landmark readers take
//! arbitrary and mutated text, and its glTF reader mutated binary glTF, and
//! never panic, never hang, and answer each bad input with an error that
//! says what was wrong.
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
/// Where the fuzzed OBJ text claims to come from: a folder that does not
/// exist, so nothing beside it (its `mtllib`) is found.
const OBJ_PATH: &str = "/nonexistent/fuzz.obj";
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
}

#[test]
fn the_landmark_reader_survives_a_mutated_landmark_file() {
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
    let path = Path::new(OBJ_PATH);
    assert!(Scan::from_obj_text(OBJ.as_bytes(), path).is_ok(), "the seed reads");
    proptest!(config(1), |(text in objish())| {
        if let Err(e) = Scan::from_obj_text(text.as_bytes(), path) {
            says_why(&e.to_string());
        }
    });
}

#[test]
fn the_obj_reader_survives_a_mutated_obj() {
    let path = Path::new(OBJ_PATH);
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

/// A small textured face as a binary glTF (the exporter's own), split into
/// its JSON and binary chunks.
fn glb_seed() -> (String, Vec<u8>) {
    let options = pde_face::pde::MeshOptions::default().with_grid(4, 5);
    let mut mesher = pde_face::face::FaceMesher::new(&pde_face::pde::SolverOptions::default(), &options).unwrap();
    let mesh = mesher.mesh(&pde_face::face::analytic_test_face()).unwrap();
    let glb = pde_face::pde::write_glb((&mesh).into(), "fuzz", None).unwrap();
    let chunk = |at: usize| {
        let len = u32::from_le_bytes(glb[at..at + 4].try_into().unwrap()) as usize;
        (&glb[at + 8..at + 8 + len], at + 8 + len)
    };
    let (json, next) = chunk(12);
    let (bin, _) = chunk(next);
    (String::from_utf8(json.to_vec()).unwrap(), bin.to_vec())
}

/// A binary glTF of these chunks, each padded to 4 bytes as the format wants.
fn glb_of(json: &str, bin: &[u8]) -> Vec<u8> {
    let pad = |bytes: &[u8], with: u8| {
        let mut v = bytes.to_vec();
        v.resize(v.len().next_multiple_of(4), with);
        v
    };
    let (json, bin) = (pad(json.as_bytes(), b' '), pad(bin, 0));
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend(((12 + 8 + json.len() + 8 + bin.len()) as u32).to_le_bytes());
    for (chunk, kind) in [(&json, 0x4E4F_534Au32), (&bin, 0x004E_4942)] {
        out.extend((chunk.len() as u32).to_le_bytes());
        out.extend(kind.to_le_bytes());
        out.extend_from_slice(chunk);
    }
    out
}

#[test]
fn the_gltf_reader_refuses_junk_with_a_reason() {
    let path = Path::new("fuzz.glb");
    let (json, bin) = glb_seed();
    let seed = glb_of(&json, &bin);
    assert!(Scan::from_glb_bytes(&seed, path).is_ok(), "the seed reads");
    // The document mutated (counts, offsets, indices, types), the chunks re-packed.
    proptest!(config(5), |(at in any::<usize>(), cut in 0usize..24, insert in jsonish())| {
        if let Err(e) = Scan::from_glb_bytes(&glb_of(&mutate(&json, at, cut, &insert), &bin), path) {
            says_why(&e.to_string());
        }
    });
    // One of its numbers (a count, offset, length, index, component type
    // or mode) replaced by one that a hostile file would hold.
    let numbers: Vec<(usize, usize)> = {
        let b = json.as_bytes();
        let mut runs = Vec::new();
        let mut i = 0;
        while i < b.len() {
            let start = i;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i > start {
                runs.push((start, i));
            }
            i += 1;
        }
        runs
    };
    let hostile = prop_oneof![
        Just("0".to_string()),
        Just("4294967295".to_string()),
        Just("2147483648".to_string()),
        Just("1000000000".to_string()),
        Just("18446744073709551616".to_string()),
        Just("-1".to_string()),
        Just("5125".to_string()),
        Just("5126".to_string()),
        (0u32..300).prop_map(|n| n.to_string()),
    ];
    proptest!(config(5), |(k in any::<usize>(), value in hostile, also in any::<usize>(), other in (0u32..70).prop_map(|n| n.to_string()))| {
        let mut text = json.clone();
        // Two numbers, the later first so that the earlier's place holds.
        let (a, b) = (numbers[k % numbers.len()], numbers[also % numbers.len()]);
        let (first, second) = if a.0 > b.0 { ((a, value), (b, other)) } else { ((b, other), (a, value)) };
        for ((start, end), with) in [first, second] {
            if text.is_char_boundary(start) && start < text.len() {
                text.replace_range(start..end.min(text.len()), &with);
            }
        }
        if let Err(e) = Scan::from_glb_bytes(&glb_of(&text, &bin), path) {
            says_why(&e.to_string());
        }
    });
    // The bytes themselves: cut, spliced and overwritten anywhere, headers included.
    proptest!(config(5), |(at in any::<usize>(), cut in 0usize..32, insert in prop::collection::vec(any::<u8>(), 0..16))| {
        let at = at % (seed.len() + 1);
        let end = (at + cut).min(seed.len());
        let bytes = [&seed[..at], &insert[..], &seed[end..]].concat();
        if let Err(e) = Scan::from_glb_bytes(&bytes, path) {
            says_why(&e.to_string());
        }
    });
}
