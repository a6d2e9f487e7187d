//! Links the cdylib with `-z nodelete` on Linux: the solver's rayon worker threads live on
//! after fmi2FreeInstance, so the library must never be unmapped by `dlclose` (see the
//! crate documentation and docs/fmu.md).

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
