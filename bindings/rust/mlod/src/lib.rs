//! Safe Rust binding of mlod (multi-layer run-time LoD for crowds of skinned characters)
//! over its C ABI (the `mlod-sys` crate). Objects free themselves on Drop; borrowers (a
//! context of an asset, a state of a mesh build) hold a lifetime on what they need; every
//! failure is an `Err(Error)` with an `ErrorKind` and the library's message; outputs are
//! caller slices checked for size. docs/bindings.md has the rules.
//!
//! ```no_run
//! let asset = mlod::Asset::load("samples/assets/cesium-man/CesiumMan.glb")?;
//! let kind = mlod::CharacterType::new(&asset, [0, 0, 0])?; // every layer, built once
//! let options = mlod::ContextOptions { max_characters: 100, ..Default::default() };
//! let mut crowd = mlod::Context::for_types(&[&kind], &options)?; // cheap: any number of them
//! let ids: Vec<_> = (0..100)
//!     .map(|i| crowd.spawn(&mlod::Character { position: [1.0 + 2.0 * i as f32, 0.0, 0.0], ..Default::default() }))
//!     .collect::<Result<_, _>>()?;
//! crowd.begin_frame(&mlod::Frame { eye: [0.0, 1.5, 0.0], dt: 1.0 / 60.0, ..Default::default() })?;
//! crowd.update_all()?;
//! let mut indices = vec![0u32; crowd.info().max_index_count as usize];
//! let n = crowd.write_indices(ids[30], &mut indices)?;
//! # Ok::<(), mlod::Error>(())
//! ```
mod asset;
mod context;
mod error;
mod layers;
mod types;

pub use asset::{Asset, AssetInfo};
pub use context::{Character, CharacterId, CharacterLod, Context, ContextInfo, ContextOptions, Frame, FrameStats,
                  RangeUpdate, Scratch};
pub use error::{Error, ErrorKind, Result};
pub use layers::{MeshLod, MeshLodInfo, MeshState, MeshStateLevel, MotionLod, ReducedSkeleton, SkeletonLod};
pub use mlod_sys as sys;
pub use types::{CharacterType, CharacterTypeInfo, LevelError};

/// The linked library's version (sys::MLOD_HEADER_VERSION layout).
pub fn library_version() -> u32 {
    unsafe { sys::mlod_get_version() }
}
