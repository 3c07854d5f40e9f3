//! The checked-in C header is what cbindgen writes from the source: a
//! changed struct or function that is not in the header fails here.
//! `HYDROSERVO_BLESS=1 cargo test -p hydroservo-control --test header`
//! rewrites it.

use std::path::Path;

#[test]
fn the_checked_in_header_is_what_cbindgen_writes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut written = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate")
        .write(&mut written);
    let path = dir.join("include/hydroservo_control.h");
    if std::env::var_os("HYDROSERVO_BLESS").is_some() {
        std::fs::write(&path, &written).unwrap();
    }
    let checked_in = std::fs::read(&path).unwrap_or_default();
    assert!(
        checked_in == written,
        "include/hydroservo_control.h is stale: run HYDROSERVO_BLESS=1 cargo test -p hydroservo-control --test header"
    );
}
