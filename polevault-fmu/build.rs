//! The macOS dylib's install name, `@rpath/PoleVault.dylib` (`PoleVault` is the model identifier): on the link line of
//! this crate's cdylib only, so every dependency is compiled with the same flags for both FMUs (and once).
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("macos") {
        println!("cargo:rustc-cdylib-link-arg=-install_name");
        println!("cargo:rustc-cdylib-link-arg=@rpath/PoleVault.dylib");
    }
}
