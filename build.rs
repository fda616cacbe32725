//! Generates the C header from `src/ffi` with cbindgen into `$OUT_DIR/liranet.h`. The committed
//! `include/liranet.h` is compared against it by the `header_is_current` test (CI fails when they
//! differ); `LIRANET_BLESS=1 cargo test --release header` rewrites the committed copy.

use std::env;
use std::path::PathBuf;

fn main() {
    let crate_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    // cbindgen reads the whole crate (a `pub const` of any module becomes a `#define` unless
    // cbindgen.toml excludes it), so the header is regenerated on any change under src/, not
    // only src/ffi: otherwise a local build can keep a stale generated header that the
    // `header_is_current` test then passes, while a clean build fails it.
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=build.rs");
    // A versioned SONAME (libliranet.so.<major>) so that programs linked against an installed copy
    // find the ABI they were built for; cmake/ installs libliranet.so.<major>.<minor>.<patch> with
    // the libliranet.so.<major> and libliranet.so links.
    if env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        let major = env::var("CARGO_PKG_VERSION_MAJOR").unwrap();
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libliranet.so.{major}");
    }
    let mut config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let (maj, min, pat) = (
        env::var("CARGO_PKG_VERSION_MAJOR").unwrap(),
        env::var("CARGO_PKG_VERSION_MINOR").unwrap(),
        env::var("CARGO_PKG_VERSION_PATCH").unwrap(),
    );
    config.after_includes = Some(format!(
        "\n#define LIRANET_VERSION_MAJOR {maj}\n#define LIRANET_VERSION_MINOR {min}\n#define LIRANET_VERSION_PATCH {pat}\n#define LIRANET_VERSION_STRING \"{maj}.{min}.{pat}\"\n"
    ));
    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("liranet.h");
    match cbindgen::Builder::new().with_crate(&crate_dir).with_config(config).generate() {
        Ok(b) => {
            b.write_to_file(&out);
        }
        Err(e) => panic!("cbindgen failed: {e}"),
    }
}
