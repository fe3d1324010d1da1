//! What the tests need, from the environment ctest sets (bindings/rust/CMakeLists.txt).
#![allow(dead_code)]
use std::path::PathBuf;
use std::sync::Mutex;

use mlod::{Asset, CharacterType};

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

// CesiumMan's default type, built once per test binary and shared by its tests (building is
// the expensive step; a type is immutable and Sync, so the tests' threads may share it). Leaked:
// it lives until the process ends.
static CESIUM_TYPE: Mutex<Option<&'static CharacterType<'static>>> = Mutex::new(None);

pub fn cesium_type() -> &'static CharacterType<'static> {
    let mut shared = CESIUM_TYPE.lock().unwrap_or_else(|e| e.into_inner());
    *shared.get_or_insert_with(|| {
        let asset: &'static Asset = Box::leak(Box::new(Asset::load(cesium()).unwrap()));
        Box::leak(Box::new(CharacterType::new(asset, [0, 0, 0]).unwrap()))
    })
}

/// A fresh directory under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("mlod-rust-{}-{}", tag, std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
