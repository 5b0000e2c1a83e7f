//! The words of an input format, derived from its parser rather than listed by hand (a hand
//! list drifts: the one this replaces had no `mesh`, `convex`, `voxels` or `swept`).
//!
//! The parser's serde types name what they expect when they meet what they do not: an
//! unknown key gets "unknown field `…`, expected one of `a`, `b`, …" (every scene type
//! denies unknown fields), an unknown enum value "unknown variant `…`, expected one of …".
//! [`vocabulary`] puts a probe in every place of every corpus text in turn — a key into each
//! object, into each object every field it lacks (as a string and as an object), each string
//! value, and beside each value every variant the probe found for it — and keeps the words
//! the errors name, besides the corpus's own keys and strings.

use std::collections::BTreeSet;

use serde_json::{Value, json};

/// A word no format has.
const PROBE: &str = "\u{1}probe";

/// The words `error_of` (a parser: the error message it gives a text, `None` if it accepts
/// it) expects anywhere in the corpus `texts`, with the corpus's own keys and strings, and
/// three that are nobody's: the empty word, a NUL and a non-ASCII letter. Sorted.
pub fn vocabulary(texts: &[String], error_of: impl Fn(&str) -> Option<String>) -> Vec<String> {
    let mut words = BTreeSet::new();
    let mut learn = |v: &Value| -> Vec<String> {
        let found = error_of(&v.to_string())
            .map(|m| expected_words(&m))
            .unwrap_or_default();
        words.extend(found.iter().cloned());
        found
    };
    let mut own = BTreeSet::new();
    for text in texts {
        let Ok(root) = serde_json::from_str::<Value>(text) else {
            continue;
        };
        for (pointer, node) in nodes(&root) {
            match node {
                Value::Object(fields) => {
                    own.extend(fields.keys().cloned());
                    let expected = learn(&with(&root, &pointer, |o| o[PROBE] = json!(0)));
                    // A missing field as a string (its variants, if it is an enum) and as
                    // an object (its fields, if it is a struct).
                    for f in expected.iter().filter(|f| !fields.contains_key(*f)) {
                        learn(&with(&root, &pointer, |o| o[f.as_str()] = json!(PROBE)));
                        learn(&with(&root, &pointer, |o| {
                            o[f.as_str()] = json!({PROBE: 0});
                        }));
                    }
                }
                Value::String(s) => {
                    own.insert(s.clone());
                    let variants = learn(&with(&root, &pointer, |v| *v = json!(PROBE)));
                    // The variant's own fields, when the string tags its object.
                    let Some((parent, _)) = pointer.rsplit_once('/') else {
                        continue;
                    };
                    if root.pointer(parent).is_some_and(Value::is_object) {
                        for w in &variants {
                            let mut v = with(&root, &pointer, |v| *v = json!(w));
                            if let Some(Value::Object(o)) = v.pointer_mut(parent) {
                                o.insert(PROBE.into(), json!(0));
                            }
                            learn(&v);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    words.extend(own);
    words.extend(["", "\u{0}", "é"].map(String::from));
    words.remove(PROBE);
    words.into_iter().collect()
}

/// The backquoted words after "expected" in a serde message.
fn expected_words(message: &str) -> Vec<String> {
    let Some(at) = message.find("expected") else {
        return Vec::new();
    };
    message[at..]
        .split('`')
        .skip(1)
        .step_by(2)
        .map(String::from)
        .collect()
}

/// Every node of `root` with its JSON pointer, root first.
fn nodes(root: &Value) -> Vec<(String, &Value)> {
    let mut out = vec![(String::new(), root)];
    let mut i = 0;
    while i < out.len() {
        let (p, v) = (out[i].0.clone(), out[i].1);
        match v {
            Value::Object(m) => {
                for (k, c) in m {
                    out.push((
                        format!("{p}/{}", k.replace('~', "~0").replace('/', "~1")),
                        c,
                    ));
                }
            }
            Value::Array(a) => {
                for (k, c) in a.iter().enumerate() {
                    out.push((format!("{p}/{k}"), c));
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// `root` with `edit` applied to the node at `pointer`.
fn with(root: &Value, pointer: &str, edit: impl FnOnce(&mut Value)) -> Value {
    let mut v = root.clone();
    if let Some(node) = v.pointer_mut(pointer) {
        edit(node);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expected_words_are_read_from_both_serde_forms() {
        // serde's two phrasings: a list, and a pair.
        assert_eq!(
            expected_words("a.b: unknown variant `x`, expected one of `ball`, `box` at line 1"),
            ["ball", "box"]
        );
        assert_eq!(
            expected_words("unknown field `x`, expected `min` or `max`"),
            ["min", "max"]
        );
        assert!(expected_words("invalid type: string `x`").is_empty());
    }
}
