//! What the expression grammar knows, for user interfaces: the action units
//! with the names that drive each side, every expression name with its
//! meaning, and FACS letters. Static methods of `Face`.

use js_sys::{Array, Object, Reflect};
use wasm_bindgen::prelude::*;

use super::face::Face;
use crate::expr::{facs_letter, Name, Sides, ACTION_UNITS};

/// A plain JS object from `(key, value)` pairs.
fn object(fields: &[(&str, JsValue)]) -> Object {
    let out = Object::new();
    for (key, value) in fields {
        // Setting a fresh plain object's own property cannot fail.
        let _ = Reflect::set(&out, &JsValue::from_str(key), value);
    }
    out
}

/// `name` as a JS string where the grammar knows it, else null.
fn known(name: String) -> JsValue {
    match Name::by_name(&name) {
        Some(_) => JsValue::from(name),
        None => JsValue::NULL,
    }
}

#[wasm_bindgen]
impl Face {
    /// The FACS action units, by number: `{number, name, sides, both, left,
    /// right}`. `sides` is "each" (each side apart), "middle" (one, on the
    /// midline) or "towards" (a direction: left or right); `both`, `left`
    /// and `right` are the expression names that move both sides or one
    /// (null where there is none), e.g. "au12", "au12-left", "au12-right".
    #[wasm_bindgen(js_name = actionUnits)]
    pub fn action_units() -> Array {
        ACTION_UNITS
            .iter()
            .map(|unit| {
                let n = unit.number;
                let sides = match unit.sides {
                    Sides::Each => "each",
                    Sides::Middle => "middle",
                    Sides::Towards => "towards",
                };
                let object = object(&[
                    ("number", n.into()),
                    ("name", unit.name.into()),
                    ("sides", sides.into()),
                    ("both", known(format!("au{n}"))),
                    ("left", known(format!("au{n}-left"))),
                    ("right", known(format!("au{n}-right"))),
                ]);
                JsValue::from(object)
            })
            .collect()
    }

    /// Every expression name: `{name, source, supported, note, meaning}`,
    /// where `source` is "control", "facs", "everyday", "paper", "emfacs",
    /// "arkit" or "vrm" and `meaning` lists `[control, weight]` pairs.
    #[wasm_bindgen(js_name = expressionNames)]
    pub fn expression_names() -> Array {
        Name::all()
            .map(|n| {
                let meaning: Array =
                    n.meaning().iter().map(|&(c, w)| JsValue::from(Array::of2(&c.name().into(), &w.into()))).collect();
                let object = object(&[
                    ("name", n.as_str().into()),
                    ("source", n.source().name().into()),
                    ("supported", n.supported().into()),
                    ("note", n.note().into()),
                    ("meaning", meaning.into()),
                ]);
                JsValue::from(object)
            })
            .collect()
    }

    /// The FACS intensity letter of `intensity` (A trace … E maximum; see
    /// `expr::FACS_LETTERS`), or null for 0 and below (and for NaN): null as
    /// the declarations say, not the `undefined` that an `Option` becomes.
    #[wasm_bindgen(js_name = facsLetter)]
    pub fn facs_letter(intensity: f64) -> JsValue {
        facs_letter(intensity).map_or(JsValue::NULL, |c| JsValue::from_str(&String::from(c)))
    }
}
