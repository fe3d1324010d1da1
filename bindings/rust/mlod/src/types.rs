//! A character type (mlod_character_type): every layer of an asset built once, shared by
//! any number of contexts. Immutable: Send + Sync (mlod.h: shared by contexts on any threads).
//! Saved to and loaded from an LoD cache file (docs/cache_format.md): a loaded type has no
//! asset behind it, hence `CharacterType<'static>`.
use std::marker::PhantomData;
use std::os::raw::c_void;
use std::path::Path;
use std::ptr::NonNull;

use crate::asset::{path_to_cstring, Asset};
use crate::error::{check, logger, need, Error, ErrorKind, Result};
use mlod_sys as sys;
use sys::Sized32;

pub use sys::mlod_character_type_info as CharacterTypeInfo;
pub use sys::mlod_level_error as LevelError;

pub struct CharacterType<'a> {
    raw: NonNull<sys::mlod_character_type>,
    info: CharacterTypeInfo,
    _asset: PhantomData<&'a Asset>,
}

unsafe impl<'a> Send for CharacterType<'a> {}
unsafe impl<'a> Sync for CharacterType<'a> {}

impl<'a> CharacterType<'a> {
    /// Build every layer of `asset` with `level_counts` levels per layer (0: the default 4).
    pub fn new(asset: &'a Asset, level_counts: [u32; sys::MLOD_LAYER_COUNT]) -> Result<CharacterType<'a>> {
        CharacterType::with_flags(asset, level_counts, 0)
    }

    /// `new` with `mlod_character_type_desc.flags` (`sys::MLOD_TYPE_COMPACT_SKINNING`).
    pub fn with_flags(asset: &'a Asset, level_counts: [u32; sys::MLOD_LAYER_COUNT], flags: u32) -> Result<CharacterType<'a>> {
        let mut desc = sys::mlod_character_type_desc::init();
        desc.level_count = level_counts;
        desc.flags = flags;
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_character_type_create", || unsafe {
            sys::mlod_character_type_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        CharacterType::wrap(raw, "mlod_character_type_create")
    }

    /// Owns `raw` (a type the library just returned with MLOD_OK) and reads its info.
    fn wrap(raw: *mut sys::mlod_character_type, call: &'static str) -> Result<CharacterType<'a>> {
        let raw = NonNull::new(raw).ok_or_else(|| Error {
            kind: ErrorKind::Internal,
            call,
            message: "returned MLOD_OK and no type".to_string(),
        })?;
        // from here Drop destroys the type, also when get_info fails
        let mut kind = CharacterType { raw, info: CharacterTypeInfo::init(), _asset: PhantomData };
        check("mlod_character_type_get_info", || unsafe {
            sys::mlod_character_type_get_info(raw.as_ptr(), &mut kind.info)
        })?;
        Ok(kind)
    }

    /// The number of bytes of this type's cache file (`to_bytes().len()`).
    pub fn cache_size(&self) -> Result<usize> {
        let mut size = 0usize;
        check("mlod_character_type_save_to_memory", || unsafe {
            sys::mlod_character_type_save_to_memory(self.raw(), std::ptr::null_mut(), 0, &mut size)
        })?;
        Ok(size)
    }

    /// Write this type's cache file into `out` (at least `cache_size()` bytes); returns the
    /// bytes written. A short slice is refused before anything is written.
    pub fn save_to_slice(&self, out: &mut [u8]) -> Result<usize> {
        let size = self.cache_size()?;
        need("mlod_character_type_save_to_memory", "out", out.len(), size)?;
        let mut written = 0usize;
        check("mlod_character_type_save_to_memory", || unsafe {
            sys::mlod_character_type_save_to_memory(self.raw(), out.as_mut_ptr() as *mut c_void, out.len(),
                                                    &mut written)
        })?;
        Ok(written)
    }

    /// This type's cache file as bytes; the same type gives the same bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut out = vec![0u8; self.cache_size()?];
        let written = self.save_to_slice(&mut out)?;
        out.truncate(written);
        Ok(out)
    }

    /// Write this type's cache file at `path` (replaced whole).
    pub fn save<P: AsRef<Path>>(&self, path: P) -> Result<()> {
        let path = path_to_cstring(path.as_ref(), "mlod_character_type_save")?;
        check("mlod_character_type_save", || unsafe { sys::mlod_character_type_save(self.raw(), path.as_ptr()) })
    }

    pub(crate) fn raw(&self) -> *mut sys::mlod_character_type {
        self.raw.as_ptr()
    }

    pub fn info(&self) -> &CharacterTypeInfo {
        &self.info
    }

    /// The measured error of `level` of `layer` (MLOD_LAYER_*) for `clip`.
    pub fn level_error(&self, layer: u32, clip: u32, level: u32) -> Result<LevelError> {
        let mut out = LevelError::init();
        check("mlod_character_type_get_level_error", || unsafe {
            sys::mlod_character_type_get_level_error(self.raw(), layer, clip, level, &mut out)
        })?;
        Ok(out)
    }

    /// The vertex buffer this type's index buffers refer to: positions (3 floats per vertex)
    /// into `positions`, at least 3 * vertex_buffer_size floats.
    pub fn vertex_positions(&self, positions: &mut [f32]) -> Result<()> {
        let n = self.info.vertex_buffer_size;
        need("mlod_character_type_get_vertex_buffer", "positions", positions.len(), 3 * n as usize)?;
        check("mlod_character_type_get_vertex_buffer", || unsafe {
            sys::mlod_character_type_get_vertex_buffer(self.raw(), positions.as_mut_ptr(), std::ptr::null_mut(),
                                                       std::ptr::null_mut(), std::ptr::null_mut(),
                                                       std::ptr::null_mut(), n)
        })
    }
}

impl CharacterType<'static> {
    /// Load a type from an LoD cache file (`mlod cook`, `save`). The file is untrusted: a
    /// truncated, corrupt or other-version file is an Err whose message names it.
    pub fn load<P: AsRef<Path>>(path: P) -> Result<CharacterType<'static>> {
        let path = path_to_cstring(path.as_ref(), "mlod_character_type_load")?;
        let mut desc = sys::mlod_character_type_load_desc::init();
        desc.path = path.as_ptr();
        CharacterType::load_desc(desc)
    }

    /// Load a type from the bytes of a cache file (`to_bytes`); only read during the call.
    pub fn from_bytes(data: &[u8]) -> Result<CharacterType<'static>> {
        let mut desc = sys::mlod_character_type_load_desc::init();
        desc.data = data.as_ptr() as *const c_void;
        desc.size = data.len();
        CharacterType::load_desc(desc)
    }

    fn load_desc(mut desc: sys::mlod_character_type_load_desc) -> Result<CharacterType<'static>> {
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_character_type_load", || unsafe {
            sys::mlod_character_type_load(&desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        CharacterType::wrap(raw, "mlod_character_type_load")
    }
}

impl<'a> Drop for CharacterType<'a> {
    fn drop(&mut self) {
        // every context over it is gone: they borrow it
        unsafe { sys::mlod_character_type_destroy(self.raw()) };
    }
}
