//! What the tests need, from the environment ctest sets (bindings/rust/CMakeLists.txt).
#![allow(dead_code)]
use std::path::PathBuf;

pub fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("{} is not set: run the tests through ctest", name))
}

pub fn cesium() -> PathBuf {
    PathBuf::from(env("MLOD_ASSETS")).join("cesium-man").join("CesiumMan.glb")
}

/// FNV-1a 64 over little-endian 32-bit words (docs/bindings.md).
pub fn fnv1a64(mut hash: u64, words: impl Iterator<Item = u32>) -> u64 {
    for word in words {
        for byte in word.to_le_bytes().iter() {
            hash ^= *byte as u64;
            hash = hash.wrapping_mul(0x100000001b3);
        }
    }
    hash
}

pub const FNV_OFFSET: u64 = 0xcbf29ce484222325;
