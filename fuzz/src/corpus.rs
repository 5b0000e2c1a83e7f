//! The seed corpora (scene files and χ inputs, from `fuzz/corpus/` and `examples/`) and
//! the words of their formats, derived from chi-plan's parsers ([`vocabulary`](fn@crate::vocabulary)).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use chi_plan::{chi_command, scene};

use crate::vocabulary::vocabulary;

/// The scene files: `fuzz/corpus/scene` and `examples/scenes`.
pub fn scene_corpus() -> &'static [String] {
    static C: OnceLock<Vec<String>> = OnceLock::new();
    C.get_or_init(|| corpus(&["fuzz/corpus/scene", "examples/scenes"]))
}

/// The words of the scene format: what [`scene::parse`] expects anywhere in
/// [`scene_corpus`].
pub fn scene_words() -> &'static [String] {
    static W: OnceLock<Vec<String>> = OnceLock::new();
    W.get_or_init(|| {
        vocabulary(scene_corpus(), |t| {
            scene::parse(t).err().map(|e| e.to_string())
        })
    })
}

/// The `chi-plan chi` inputs: `fuzz/corpus/chi` and `examples/chi`.
pub fn chi_corpus() -> &'static [String] {
    static C: OnceLock<Vec<String>> = OnceLock::new();
    C.get_or_init(|| corpus(&["fuzz/corpus/chi", "examples/chi"]))
}

/// The words of the `chi` input format: what [`chi_command::parse`] expects anywhere in
/// [`chi_corpus`].
pub fn chi_words() -> &'static [String] {
    static W: OnceLock<Vec<String>> = OnceLock::new();
    W.get_or_init(|| {
        vocabulary(chi_corpus(), |t| {
            chi_command::parse(t).err().map(|e| e.to_string())
        })
    })
}

/// The repository root.
pub fn root() -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    while !p.join("fuzz").join("corpus").is_dir() {
        assert!(
            p.pop(),
            "fuzz/corpus not found above {}",
            env!("CARGO_MANIFEST_DIR")
        );
    }
    p
}

/// The texts of every `.json` file in the given directories (relative to the root).
pub fn corpus(dirs: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    for d in dirs {
        let dir = root().join(d);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        files.sort();
        out.extend(files.iter().map(|p| read(p)));
    }
    assert!(!out.is_empty(), "empty corpus {dirs:?}");
    out
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
