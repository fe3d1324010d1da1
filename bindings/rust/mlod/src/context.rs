//! The crowd context (mlod_context): characters, frames and their outputs into slices.
use std::marker::PhantomData;
use std::ptr::NonNull;

use crate::asset::Asset;
use crate::error::{check, logger, need, Error, ErrorKind, Result};
use crate::types::CharacterType;
use mlod_sys as sys;
use sys::Sized32;

pub use sys::mlod_character_lod as CharacterLod;
pub use sys::mlod_context_info as ContextInfo;
pub use sys::mlod_frame_stats as FrameStats;

/// A character's id: slot and generation; a destroyed one is refused (InvalidHandle).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CharacterId(pub u64);

/// mlod_context_desc; zero (and None) means the library's default in every field.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContextOptions {
    pub max_characters: u32,
    pub mesh_mode: u32,
    pub metric: u32,
    /// Per layer (near, far): metres for the distance metric, pixels for screen size.
    pub ranges: Option<[(f32, f32); sys::MLOD_LAYER_COUNT]>,
    pub level_counts: [u32; sys::MLOD_LAYER_COUNT],
    pub hysteresis: f32,
    pub full_detail_layers: u32,
    pub flags: u32,
    pub isa: u32,
    pub max_update_interval: u32,
    /// The screen-error metric's bound, pixels (0: the default).
    pub pixel_tolerance: f32,
}

impl ContextOptions {
    fn to_c(&self) -> sys::mlod_context_desc {
        let mut d = sys::mlod_context_desc::init();
        d.max_characters = self.max_characters;
        d.mesh_mode = self.mesh_mode;
        d.metric = self.metric;
        if let Some(ranges) = self.ranges {
            for (layer, (near, far)) in ranges.iter().enumerate() {
                d.range_near[layer] = *near;
                d.range_far[layer] = *far;
            }
        }
        d.level_count = self.level_counts;
        d.hysteresis = self.hysteresis;
        d.full_detail_layers = self.full_detail_layers;
        d.flags = self.flags;
        d.isa = self.isa;
        d.max_update_interval = self.max_update_interval;
        d.pixel_tolerance = self.pixel_tolerance;
        d.logger = logger();
        d
    }
}

/// mlod_character_desc (speed 0 means 1; radius 0 the type's bounding radius, in its units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Character {
    pub clip: u32,
    pub time: f32,
    pub speed: f32,
    pub position: [f32; 3],
    pub yaw: f32,
    pub radius: f32,
    pub lod_bias: f32,
    pub flags: u32,
    /// Index into the context's types (Context::for_types); 0 for a one-type context.
    pub type_index: u32,
}

impl Character {
    fn to_c(&self) -> sys::mlod_character_desc {
        let mut d = sys::mlod_character_desc::init();
        d.clip = self.clip;
        d.time = self.time;
        d.speed = self.speed;
        d.position = self.position;
        d.yaw = self.yaw;
        d.radius = self.radius;
        d.lod_bias = self.lod_bias;
        d.flags = self.flags;
        d.r#type = self.type_index;
        d
    }

    fn from_c(d: &sys::mlod_character_desc) -> Character {
        Character {
            clip: d.clip,
            time: d.time,
            speed: d.speed,
            position: d.position,
            yaw: d.yaw,
            radius: d.radius,
            lod_bias: d.lod_bias,
            flags: d.flags,
            type_index: d.r#type,
        }
    }
}

/// mlod_frame_desc.
#[derive(Clone, Copy, Debug, Default)]
pub struct Frame {
    pub eye: [f32; 3],
    pub dt: f32,
    pub vertical_fov: f32,
    pub viewport_height: f32,
    pub budget: u32,
    pub budget_limit: u64,
    /// The unit view direction and the viewport width in pixels, given together: the
    /// screen-error metric then bounds the pixel scale off the view axis too. Both 0: on-axis.
    pub forward: [f32; 3],
    pub viewport_width: f32,
}

/// Scratch memory of one calling thread (update ranges, CPU skinning).
pub struct Scratch(Vec<u8>);

/// A crowd of one asset's characters. mlod.h: reads (lod, palette, indices, skin with the
/// caller's own scratch) are safe from several threads at once, so the context is Sync and
/// they take &self; everything that changes it takes &mut self; updates of disjoint ranges
/// run in parallel through `split_update`.
pub struct Context<'a> {
    raw: NonNull<sys::mlod_context>,
    info: ContextInfo,
    scratch: Scratch,
    _borrows: PhantomData<&'a ()>, // the asset or the types it reads
}

unsafe impl<'a> Send for Context<'a> {}
unsafe impl<'a> Sync for Context<'a> {}

impl<'a> Context<'a> {
    /// A crowd over character types built once (cheap; the types are borrowed for its life
    /// and may serve other contexts at the same time). `options.level_counts` must be zero:
    /// the types hold them.
    pub fn for_types(types: &[&'a CharacterType<'_>], options: &ContextOptions) -> Result<Context<'a>> {
        if types.is_empty() || types.len() > u32::MAX as usize {
            return Err(Error { kind: ErrorKind::InvalidArgument, call: "mlod_context_create_for_types",
                               message: format!("{} types: expected 1 or more", types.len()) });
        }
        let raws: Vec<*const sys::mlod_character_type> = types.iter().map(|t| t.raw() as *const _).collect();
        let desc = options.to_c();
        let mut raw = std::ptr::null_mut();
        check("mlod_context_create_for_types", || unsafe {
            sys::mlod_context_create_for_types(raws.as_ptr(), raws.len() as u32, &desc, sys::MLOD_HEADER_VERSION,
                                               &mut raw)
        })?;
        Context::wrap(NonNull::new(raw).expect("mlod_context_create_for_types returned MLOD_OK and no context"))
    }

    /// A one-type crowd context of `asset` (builds every layer; the asset is borrowed for its
    /// life). Deprecated in mlod.h: CharacterType::new once, then Context::for_types.
    pub fn new(asset: &'a Asset, options: &ContextOptions) -> Result<Context<'a>> {
        let desc = options.to_c();
        let mut raw = std::ptr::null_mut();
        check("mlod_context_create", || unsafe {
            sys::mlod_context_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        Context::wrap(NonNull::new(raw).expect("mlod_context_create returned MLOD_OK and no context"))
    }

    fn wrap(raw: NonNull<sys::mlod_context>) -> Result<Context<'a>> {
        let mut ctx = Context { raw, info: ContextInfo::init(), scratch: Scratch(Vec::new()), _borrows: PhantomData };
        check("mlod_context_get_info", || unsafe { sys::mlod_context_get_info(raw.as_ptr(), &mut ctx.info) })?;
        ctx.scratch = ctx.new_scratch();
        Ok(ctx)
    }

    fn raw(&self) -> *mut sys::mlod_context {
        self.raw.as_ptr()
    }

    pub fn info(&self) -> &ContextInfo {
        &self.info
    }

    pub fn new_scratch(&self) -> Scratch {
        Scratch(vec![0u8; self.info.scratch_size.max(1) as usize])
    }

    pub fn spawn(&mut self, character: &Character) -> Result<CharacterId> {
        let desc = character.to_c();
        let mut id = 0;
        check("mlod_character_create", || unsafe { sys::mlod_character_create(self.raw(), &desc, &mut id) })?;
        Ok(CharacterId(id))
    }

    pub fn despawn(&mut self, id: CharacterId) -> Result<()> {
        check("mlod_character_destroy", || unsafe { sys::mlod_character_destroy(self.raw(), id.0) })
    }

    pub fn get(&self, id: CharacterId) -> Result<Character> {
        let mut desc = sys::mlod_character_desc::init();
        check("mlod_character_get", || unsafe { sys::mlod_character_get(self.raw(), id.0, &mut desc) })?;
        Ok(Character::from_c(&desc))
    }

    pub fn set(&mut self, id: CharacterId, character: &Character) -> Result<()> {
        let desc = character.to_c();
        check("mlod_character_set", || unsafe { sys::mlod_character_set(self.raw(), id.0, &desc) })
    }

    pub fn begin_frame(&mut self, frame: &Frame) -> Result<()> {
        let mut d = sys::mlod_frame_desc::init();
        d.eye = frame.eye;
        d.dt = frame.dt;
        d.vertical_fov = frame.vertical_fov;
        d.viewport_height = frame.viewport_height;
        d.budget = frame.budget;
        d.budget_limit = frame.budget_limit;
        d.forward = frame.forward;
        d.viewport_width = frame.viewport_width;
        check("mlod_context_begin_frame", || unsafe { sys::mlod_context_begin_frame(self.raw(), &d) })
    }

    /// Update slots [first, first + count) with the context's own scratch.
    pub fn update(&mut self, first: u32, count: u32) -> Result<()> {
        let raw = self.raw();
        let scratch = &mut self.scratch.0;
        check("mlod_context_update_range", || unsafe {
            sys::mlod_context_update_range(raw, first, count, scratch.as_mut_ptr().cast(), scratch.len() as u32)
        })
    }

    /// Update every slot.
    pub fn update_all(&mut self) -> Result<()> {
        self.update(0, self.info.max_characters)
    }

    /// The pool cut into `parts` disjoint ranges, each updatable from its own thread
    /// (std::thread::scope); the context stays borrowed until they are dropped.
    pub fn split_update(&mut self, parts: u32) -> Vec<RangeUpdate<'_>> {
        let total = self.info.max_characters;
        let parts = parts.max(1).min(total.max(1));
        let step = (total + parts - 1) / parts;
        (0..parts)
            .map(|p| p * step)
            .filter(|first| *first < total)
            .map(|first| RangeUpdate {
                raw: self.raw,
                first,
                count: step.min(total - first),
                _context: PhantomData,
            })
            .collect()
    }

    pub fn lod(&self, id: CharacterId) -> Result<CharacterLod> {
        let mut lod = CharacterLod::init();
        check("mlod_character_get_lod", || unsafe { sys::mlod_character_get_lod(self.raw(), id.0, &mut lod) })?;
        Ok(lod)
    }

    /// The skinning palette: joint_count column-major 4x4 matrices (16 floats each).
    pub fn palette(&self, id: CharacterId, out: &mut [f32]) -> Result<()> {
        let joints = self.info.joint_count;
        need("mlod_character_get_palette", "palette", out.len(), 16 * joints as usize)?;
        check("mlod_character_get_palette", || unsafe {
            sys::mlod_character_get_palette(self.raw(), id.0, out.as_mut_ptr(), joints)
        })
    }

    /// The current level's index buffer into `out`; returns the number of indices written.
    pub fn write_indices(&self, id: CharacterId, out: &mut [u32]) -> Result<usize> {
        let mut count = 0;
        let capacity = out.len().min(u32::MAX as usize) as u32;
        check("mlod_character_write_indices", || unsafe {
            sys::mlod_character_write_indices(self.raw(), id.0, 4, out.as_mut_ptr().cast(), capacity, &mut count)
        })?;
        Ok(count as usize)
    }

    /// CPU Power-Skinned positions (and normals) of the vertices the current level uses, at
    /// their ids, 3 floats per vertex; each slice holds at least 3 * vertex_buffer_size floats.
    pub fn skin(&self, id: CharacterId, scratch: &mut Scratch, positions: &mut [f32],
                normals: Option<&mut [f32]>) -> Result<()> {
        let n = self.info.vertex_buffer_size;
        need("mlod_character_skin", "positions", positions.len(), 3 * n as usize)?;
        need("mlod_character_skin", "scratch", scratch.0.len(), self.info.scratch_size as usize)?;
        let normals_ptr = match normals {
            Some(normals) => {
                need("mlod_character_skin", "normals", normals.len(), 3 * n as usize)?;
                normals.as_mut_ptr()
            }
            None => std::ptr::null_mut(),
        };
        check("mlod_character_skin", || unsafe {
            sys::mlod_character_skin(self.raw(), id.0, scratch.0.as_mut_ptr().cast(), scratch.0.len() as u32,
                                     positions.as_mut_ptr(), 12, normals_ptr, 12, n)
        })
    }

    pub fn stats(&self) -> Result<FrameStats> {
        let mut stats = FrameStats::init();
        check("mlod_context_get_stats", || unsafe { sys::mlod_context_get_stats(self.raw(), &mut stats) })?;
        Ok(stats)
    }

    /// Characters per level of `layer` (MLOD_LAYER_*).
    pub fn histogram(&self, layer: u32) -> Result<Vec<u32>> {
        let levels = *self.info.level_count.get(layer as usize).unwrap_or(&0);
        let mut out = vec![0u32; levels.max(1) as usize];
        check("mlod_context_get_level_histogram", || unsafe {
            sys::mlod_context_get_level_histogram(self.raw(), layer, out.as_mut_ptr(), levels)
        })?;
        out.truncate(levels as usize);
        Ok(out)
    }
}

impl<'a> Drop for Context<'a> {
    fn drop(&mut self) {
        unsafe { sys::mlod_context_destroy(self.raw()) };
    }
}

/// One range of the pool for one thread (Context::split_update).
pub struct RangeUpdate<'c> {
    raw: NonNull<sys::mlod_context>,
    first: u32,
    count: u32,
    _context: PhantomData<&'c mut ()>,
}

// mlod.h: update_range calls on disjoint ranges may run on different threads at once.
unsafe impl<'c> Send for RangeUpdate<'c> {}

impl<'c> RangeUpdate<'c> {
    pub fn first(&self) -> u32 {
        self.first
    }

    pub fn count(&self) -> u32 {
        self.count
    }

    pub fn run(&mut self, scratch: &mut Scratch) -> Result<()> {
        let (raw, first, count) = (self.raw.as_ptr(), self.first, self.count);
        check("mlod_context_update_range", || unsafe {
            sys::mlod_context_update_range(raw, first, count, scratch.0.as_mut_ptr().cast(), scratch.0.len() as u32)
        })
    }
}
