//! Regression (found by `fuzz/tests/fuzz_inputs.rs`): a mutated scene whose key held a
//! newline (`"mi\n"` for `"min"`) gave a two-line error, since the JSON path quoted the key
//! and only the message had its newlines replaced. Errors are one line, path included.

#[test]
fn an_unknown_key_with_a_newline_gives_a_one_line_error() {
    let text =
        "{\"workspace\": {\"mi\\n\": [0, 0], \"max\": [4, 4]}, \"grid\": {\"cells\": [4, 4]},
                \"start\": [0.5, 0.5], \"goal\": [3.5, 3.5]}";
    let e = chi_plan::scene::parse(text).unwrap_err();
    let m = e.to_string();
    assert!(!m.contains('\n') && !m.contains('\r'), "{m:?}");
    assert!(m.contains("unknown field"), "{m:?}");
}
