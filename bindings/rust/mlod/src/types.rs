//! A character type (mlod_character_type): every layer of an asset built once, shared by
//! any number of contexts. Immutable: Send + Sync (mlod.h: shared by contexts on any threads).
use std::marker::PhantomData;
use std::ptr::NonNull;

use crate::asset::Asset;
use crate::error::{check, logger, need, Result};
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
        let mut desc = sys::mlod_character_type_desc::init();
        desc.level_count = level_counts;
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_character_type_create", || unsafe {
            sys::mlod_character_type_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        let raw = NonNull::new(raw).expect("mlod_character_type_create returned MLOD_OK and no type");
        let mut kind = CharacterType { raw, info: CharacterTypeInfo::init(), _asset: PhantomData };
        check("mlod_character_type_get_info", || unsafe {
            sys::mlod_character_type_get_info(raw.as_ptr(), &mut kind.info)
        })?;
        Ok(kind)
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

impl<'a> Drop for CharacterType<'a> {
    fn drop(&mut self) {
        // every context over it is gone: they borrow it
        unsafe { sys::mlod_character_type_destroy(self.raw()) };
    }
}
