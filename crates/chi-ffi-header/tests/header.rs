//! The checked-in header `include/chi_plan.h` is what cbindgen generates from the sources now.
//! Regenerate it with `CHI_BLESS=1 cargo test -p chi-ffi-header`.

#[test]
fn checked_in_header_is_current() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../chi-ffi");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml")).unwrap();
    let bindings = cbindgen::generate_with_config(dir, config).expect("cbindgen");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).unwrap();
    let path = format!("{dir}/include/chi_plan.h");
    if std::env::var_os("CHI_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == fresh,
        "include/chi_plan.h is stale: run CHI_BLESS=1 cargo test -p chi-ffi-header"
    );
}
