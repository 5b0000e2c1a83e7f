//! Token-aware mutation of corpus texts: numbers swapped for nasty ones, string tokens for
//! other words of the format, bytes deleted, duplicated, inserted, the text cut short.

use proptest::prelude::*;

/// Numbers that break arithmetic: zero and signed zero, tiny and huge magnitudes, values at
/// integer boundaries, and ordinary ones.
pub const NASTY: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "2",
    "3",
    "7",
    "16",
    "1e-9",
    "1e9",
    "-1e9",
    "1e-12",
    "1e-300",
    "4.9e-324",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "1e400",
    "-1e400",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "9007199254740993",
    "100000",
    "0.1",
    "-7.5",
    "1e5",
    "123456789012",
];

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Edit {
    /// Replace the `n`-th number token (mod count) by `NASTY[k]`.
    Number(usize, usize),
    /// Delete `len` bytes at `at` (mod length).
    Delete(usize, u8),
    /// Copy `len` bytes from `from` to `at`.
    Duplicate(usize, u8, usize),
    /// Insert a byte at `at`.
    Insert(usize, u8),
    /// Replace the `n`-th string token by word `k` (mod count) of the format's
    /// [`vocabulary`](fn@crate::vocabulary).
    Word(usize, usize),
    /// Cut the text at `at`.
    Truncate(usize),
}

/// A random edit.
pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), 0..NASTY.len()).prop_map(|(n, k)| Edit::Number(n, k)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, l)| Edit::Delete(a, l % 16 + 1)),
        1 => (any::<usize>(), any::<u8>(), any::<usize>())
            .prop_map(|(f, l, a)| Edit::Duplicate(f, l % 32 + 1, a)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Edit::Insert(a, b)),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(n, k)| Edit::Word(n, k)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// Byte ranges (start, end) in a text.
type Spans = Vec<(usize, usize)>;

/// Byte spans of the number tokens and of the string contents of a JSON text.
fn tokens(text: &[u8]) -> (Spans, Spans) {
    let (mut nums, mut strs) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        if c == b'"' {
            let s = i + 1;
            i = s;
            while i < text.len() && text[i] != b'"' {
                i += 1 + usize::from(text[i] == b'\\');
            }
            strs.push((s, i.min(text.len())));
            i += 1;
        } else if c == b'-' || c.is_ascii_digit() {
            let s = i;
            while i < text.len()
                && matches!(text[i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E')
            {
                i += 1;
            }
            nums.push((s, i));
        } else {
            i += 1;
        }
    }
    (nums, strs)
}

/// `text` with `edits` applied in order, words drawn from `words` (the result may be invalid
/// UTF-8 or JSON: both are inputs a parser must refuse cleanly).
pub fn mutate(text: &str, edits: &[Edit], words: &[String]) -> Vec<u8> {
    let mut t = text.as_bytes().to_vec();
    for e in edits {
        let n = t.len().max(1);
        match *e {
            Edit::Number(k, v) | Edit::Word(k, v) => {
                let (nums, strs) = tokens(&t);
                let (list, word) = if matches!(e, Edit::Number(..)) {
                    (nums, NASTY[v % NASTY.len()])
                } else if words.is_empty() {
                    (strs, "")
                } else {
                    (strs, words[v % words.len()].as_str())
                };
                if let Some(&(a, b)) = list.get(k % list.len().max(1)) {
                    t.splice(a..b, word.bytes());
                }
            }
            Edit::Delete(a, l) => {
                let a = a % n;
                let b = (a + usize::from(l)).min(t.len());
                t.drain(a.min(b)..b);
            }
            Edit::Duplicate(f, l, a) => {
                let f = f % n;
                let piece: Vec<u8> = t[f.min(t.len())..(f + usize::from(l)).min(t.len())].to_vec();
                let a = a % (t.len() + 1);
                t.splice(a..a, piece);
            }
            Edit::Insert(a, b) => {
                let a = a % (t.len() + 1);
                t.insert(a, b);
            }
            Edit::Truncate(a) => t.truncate(a % n),
        }
    }
    t
}

/// A corpus text (by index) under up to 6 edits.
pub fn mutated(corpus_len: usize) -> impl Strategy<Value = (usize, Vec<Edit>)> {
    (0..corpus_len, prop::collection::vec(edit(), 0..6))
}
