//! The committed header must equal what cbindgen generates from this source.

#[test]
fn header_is_current() {
    let generated = include_str!(concat!(env!("OUT_DIR"), "/liranet.h"));
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/include/liranet.h");
    if std::env::var_os("LIRANET_BLESS").is_some() {
        std::fs::write(path, generated).expect("write include/liranet.h");
        return;
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/liranet.h is stale: regenerate with `LIRANET_BLESS=1 cargo test --release header` and commit it"
    );
}

#[test]
fn header_version_macros_match_cargo_toml() {
    // Read the version from Cargo.toml's text (not from the code under test).
    let toml = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
    let ws = toml.split("[workspace.package]").nth(1).expect("[workspace.package]");
    let line = ws.lines().find(|l| l.trim_start().starts_with("version")).expect("version line");
    let version = line.split('"').nth(1).expect("quoted version");
    let mut parts = version.split('.');
    let header = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/include/liranet.h")).unwrap();
    for name in ["MAJOR", "MINOR", "PATCH"] {
        let want = parts.next().unwrap();
        let needle = format!("#define LIRANET_VERSION_{name} {want}\n");
        assert!(header.contains(&needle), "header lacks {needle:?}");
    }
    assert!(header.contains(&format!("#define LIRANET_VERSION_STRING \"{version}\"")));
    let v = unsafe { std::ffi::CStr::from_ptr(super::status::liranet_version()) };
    assert_eq!(v.to_str().unwrap(), version);
}
