//! Links libmlod: the directory of $MLOD_LIBRARY (the library file) or $MLOD_LIB_DIR, else the
//! system linker's search path. At run time the loader finds it as for any shared library
//! (installed, LD_LIBRARY_PATH, or the rpath of the final binary).
use std::env;
use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-env-changed=MLOD_LIBRARY");
    println!("cargo:rerun-if-env-changed=MLOD_LIB_DIR");
    let dir = env::var_os("MLOD_LIB_DIR").map(PathBuf::from).or_else(|| {
        env::var_os("MLOD_LIBRARY").and_then(|lib| PathBuf::from(lib).parent().map(|p| p.to_path_buf()))
    });
    if let Some(dir) = dir {
        println!("cargo:rustc-link-search=native={}", dir.display());
    }
    println!("cargo:rustc-link-lib=dylib=mlod");
}
