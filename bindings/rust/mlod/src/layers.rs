//! The per-layer APIs: skeleton (labels, reduced skeletons), mesh (build, states with
//! levels and single records), motion (levels, sampling). Builds are immutable and
//! shareable (Send + Sync); per-character states are used by one thread at a time (Send).
use std::marker::PhantomData;
use std::ptr::NonNull;

use crate::asset::Asset;
use crate::error::{check, logger, need, Result};
use mlod_sys as sys;
use sys::Sized32;

pub use sys::mlod_mesh_lod_info as MeshLodInfo;
pub use sys::mlod_mesh_state_level as MeshStateLevel;

macro_rules! handle {
    ($name:ident, $raw:ty, $destroy:path) => {
        impl<'a> Drop for $name<'a> {
            fn drop(&mut self) {
                unsafe { $destroy(self.raw.as_ptr()) };
            }
        }
    };
}

fn created<T>(raw: *mut T, call: &str) -> NonNull<T> {
    NonNull::new(raw).unwrap_or_else(|| panic!("{} returned MLOD_OK and no object", call))
}

/// The skeleton layer of an asset: labels, energies, drop orders.
pub struct SkeletonLod<'a> {
    raw: NonNull<sys::mlod_skeleton_lod>,
    joints: u32,
    _asset: PhantomData<&'a Asset>,
}
unsafe impl<'a> Send for SkeletonLod<'a> {}
unsafe impl<'a> Sync for SkeletonLod<'a> {}
handle!(SkeletonLod, sys::mlod_skeleton_lod, sys::mlod_skeleton_lod_destroy);

impl<'a> SkeletonLod<'a> {
    pub fn new(asset: &'a Asset) -> Result<SkeletonLod<'a>> {
        SkeletonLod::with_options(asset, sys::MLOD_SKELETON_HOLD_CLIP_MEAN, sys::MLOD_SKELETON_ORDER_MEASURED)
    }

    /// `new` with `mlod_skeleton_lod_desc.hold` and `.order` (`sys::MLOD_SKELETON_HOLD_*`,
    /// `sys::MLOD_SKELETON_ORDER_*`; the paper's mode is BIND with ENERGY).
    pub fn with_options(asset: &'a Asset, hold: u32, order: u32) -> Result<SkeletonLod<'a>> {
        let mut desc = sys::mlod_skeleton_lod_desc::init();
        desc.logger = logger();
        desc.hold = hold;
        desc.order = order;
        let mut raw = std::ptr::null_mut();
        check("mlod_skeleton_lod_create", || unsafe {
            sys::mlod_skeleton_lod_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        Ok(SkeletonLod { raw: created(raw, "mlod_skeleton_lod_create"), joints: asset.info().joint_count,
                         _asset: PhantomData })
    }

    /// MLOD_LABEL_* of every joint.
    pub fn labels(&self) -> Result<Vec<u32>> {
        let mut out = vec![0u32; self.joints as usize];
        check("mlod_skeleton_lod_get_labels", || unsafe {
            sys::mlod_skeleton_lod_get_labels(self.raw.as_ptr(), out.as_mut_ptr(), self.joints)
        })?;
        Ok(out)
    }

    pub fn level_count(&self, clip: i32) -> Result<u32> {
        let mut n = 0;
        check("mlod_skeleton_lod_get_level_count", || unsafe {
            sys::mlod_skeleton_lod_get_level_count(self.raw.as_ptr(), clip, &mut n)
        })?;
        Ok(n)
    }

    /// Kept count, threshold and measured error of one level of `clip`'s drop order.
    pub fn level_info(&self, clip: i32, level: u32) -> Result<sys::mlod_skeleton_level_info> {
        let mut out = sys::mlod_skeleton_level_info::init();
        check("mlod_skeleton_lod_get_level_info", || unsafe {
            sys::mlod_skeleton_lod_get_level_info(self.raw.as_ptr(), clip, level, &mut out)
        })?;
        Ok(out)
    }

    pub fn reduced(&self) -> Result<ReducedSkeleton<'_>> {
        let mut raw = std::ptr::null_mut();
        check("mlod_reduced_skeleton_create", || unsafe {
            sys::mlod_reduced_skeleton_create(self.raw.as_ptr(), sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        Ok(ReducedSkeleton { raw: created(raw, "mlod_reduced_skeleton_create"), joints: self.joints,
                             _lod: PhantomData })
    }
}

/// One character's reduced skeleton: Send, not Sync (one thread at a time, it holds scratch):
/// ```compile_fail
/// fn shared<T: Sync>() {}
/// shared::<mlod::ReducedSkeleton<'static>>();
/// ```
pub struct ReducedSkeleton<'a> {
    raw: NonNull<sys::mlod_reduced_skeleton>,
    joints: u32,
    _lod: PhantomData<&'a SkeletonLod<'a>>,
}
unsafe impl<'a> Send for ReducedSkeleton<'a> {}
handle!(ReducedSkeleton, sys::mlod_reduced_skeleton, sys::mlod_reduced_skeleton_destroy);

impl<'a> ReducedSkeleton<'a> {
    pub fn extract(&mut self, clip: i32, threshold: f32) -> Result<()> {
        check("mlod_reduced_skeleton_extract", || unsafe {
            sys::mlod_reduced_skeleton_extract(self.raw.as_ptr(), clip, threshold)
        })
    }

    /// Original indices of the kept joints, ascending.
    pub fn kept_joints(&self) -> Result<Vec<u16>> {
        let mut kept = vec![0u16; self.joints as usize];
        let mut count = 0;
        check("mlod_reduced_skeleton_get_joints", || unsafe {
            sys::mlod_reduced_skeleton_get_joints(self.raw.as_ptr(), self.joints, kept.as_mut_ptr(),
                                                  std::ptr::null_mut(), std::ptr::null_mut(), &mut count,
                                                  std::ptr::null_mut())
        })?;
        kept.truncate(count as usize);
        Ok(kept)
    }

    /// Full-size palette (16 floats per joint) of `clip` at `time` on the kept joints.
    pub fn evaluate_palette(&mut self, clip: u32, time: f32, flags: u32, out: &mut [f32]) -> Result<()> {
        need("mlod_reduced_skeleton_evaluate_palette", "palette", out.len(), 16 * self.joints as usize)?;
        check("mlod_reduced_skeleton_evaluate_palette", || unsafe {
            sys::mlod_reduced_skeleton_evaluate_palette(self.raw.as_ptr(), clip, time, flags, out.as_mut_ptr(),
                                                        self.joints)
        })
    }
}

/// The motion layer of one clip.
pub struct MotionLod<'a> {
    raw: NonNull<sys::mlod_motion_lod>,
    joints: u32,
    _asset: PhantomData<&'a Asset>,
}
unsafe impl<'a> Send for MotionLod<'a> {}
unsafe impl<'a> Sync for MotionLod<'a> {}
handle!(MotionLod, sys::mlod_motion_lod, sys::mlod_motion_lod_destroy);

impl<'a> MotionLod<'a> {
    pub fn new(asset: &'a Asset, clip: u32) -> Result<MotionLod<'a>> {
        let mut desc = sys::mlod_motion_lod_desc::init();
        desc.clip_index = clip;
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_motion_lod_create", || unsafe {
            sys::mlod_motion_lod_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        Ok(MotionLod { raw: created(raw, "mlod_motion_lod_create"), joints: asset.info().joint_count,
                       _asset: PhantomData })
    }

    pub fn level_count(&self) -> Result<u32> {
        let mut n = 0;
        check("mlod_motion_lod_get_level_count", || unsafe {
            sys::mlod_motion_lod_get_level_count(self.raw.as_ptr(), &mut n)
        })?;
        Ok(n)
    }

    pub fn level_for_alpha(&self, alpha: f32) -> Result<u32> {
        let mut level = 0;
        check("mlod_motion_lod_level_for_alpha", || unsafe {
            sys::mlod_motion_lod_level_for_alpha(self.raw.as_ptr(), alpha, &mut level)
        })?;
        Ok(level)
    }

    /// Local TRS (10 floats per joint) of `level` at `time`; `cursor` is the caller's.
    pub fn sample(&self, level: u32, time: f32, flags: u32, cursor: Option<&mut u32>, out: &mut [f32]) -> Result<()> {
        need("mlod_motion_lod_sample", "out", out.len(), 10 * self.joints as usize)?;
        let cursor = cursor.map_or(std::ptr::null_mut(), |c| c as *mut u32);
        check("mlod_motion_lod_sample", || unsafe {
            sys::mlod_motion_lod_sample(self.raw.as_ptr(), level, time, flags, cursor, out.as_mut_ptr(), self.joints)
        })
    }
}

/// The mesh layer of an asset: collapses over one vertex buffer, optional shared levels.
pub struct MeshLod<'a> {
    raw: NonNull<sys::mlod_mesh_lod>,
    info: MeshLodInfo,
    _asset: PhantomData<&'a Asset>,
}
unsafe impl<'a> Send for MeshLod<'a> {}
unsafe impl<'a> Sync for MeshLod<'a> {}
handle!(MeshLod, sys::mlod_mesh_lod, sys::mlod_mesh_lod_destroy);

impl<'a> MeshLod<'a> {
    /// Build with the defaults and `shared_level_count` shared levels (0: none).
    pub fn new(asset: &'a Asset, shared_level_count: u32) -> Result<MeshLod<'a>> {
        let mut desc = sys::mlod_mesh_lod_desc::init();
        desc.shared_level_count = shared_level_count;
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_mesh_lod_create", || unsafe {
            sys::mlod_mesh_lod_create(asset.raw(), &desc, sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        let mut lod = MeshLod { raw: created(raw, "mlod_mesh_lod_create"), info: MeshLodInfo::init(),
                                _asset: PhantomData };
        check("mlod_mesh_lod_get_info", || unsafe { sys::mlod_mesh_lod_get_info(raw, &mut lod.info) })?;
        Ok(lod)
    }

    pub fn info(&self) -> &MeshLodInfo {
        &self.info
    }

    pub fn state(&self) -> Result<MeshState<'_>> {
        let mut raw = std::ptr::null_mut();
        check("mlod_mesh_state_create", || unsafe {
            sys::mlod_mesh_state_create(self.raw.as_ptr(), sys::MLOD_HEADER_VERSION, &mut raw)
        })?;
        Ok(MeshState { raw: created(raw, "mlod_mesh_state_create"), _lod: PhantomData })
    }
}

/// One character's mesh: moved by ratio, level or single records. Used by one thread at a
/// time (mlod.h), so it is Send but not Sync:
/// ```compile_fail
/// fn shared<T: Sync>() {}
/// shared::<mlod::MeshState<'static>>();
/// ```
pub struct MeshState<'a> {
    raw: NonNull<sys::mlod_mesh_state>,
    _lod: PhantomData<&'a MeshLod<'a>>,
}
unsafe impl<'a> Send for MeshState<'a> {}
handle!(MeshState, sys::mlod_mesh_state, sys::mlod_mesh_state_destroy);

impl<'a> MeshState<'a> {
    pub fn set_triangle_ratio(&mut self, ratio: f32) -> Result<()> {
        check("mlod_mesh_state_set_triangle_ratio", || unsafe {
            sys::mlod_mesh_state_set_triangle_ratio(self.raw.as_ptr(), ratio)
        })
    }

    pub fn set_level(&mut self, level: u32) -> Result<()> {
        check("mlod_mesh_state_set_level", || unsafe { sys::mlod_mesh_state_set_level(self.raw.as_ptr(), level) })
    }

    pub fn apply(&mut self, record: u32) -> Result<()> {
        check("mlod_mesh_state_apply_record", || unsafe {
            sys::mlod_mesh_state_apply_record(self.raw.as_ptr(), record)
        })
    }

    pub fn undo(&mut self, record: u32) -> Result<()> {
        check("mlod_mesh_state_undo_record", || unsafe { sys::mlod_mesh_state_undo_record(self.raw.as_ptr(), record) })
    }

    pub fn level(&self) -> Result<MeshStateLevel> {
        let mut level = MeshStateLevel::init();
        check("mlod_mesh_state_get_level", || unsafe { sys::mlod_mesh_state_get_level(self.raw.as_ptr(), &mut level) })?;
        Ok(level)
    }

    /// The current index buffer into `out`; returns the number of indices written.
    pub fn write_indices(&self, out: &mut [u32]) -> Result<usize> {
        let mut count = 0;
        let capacity = out.len().min(u32::MAX as usize) as u32;
        check("mlod_mesh_state_write_indices", || unsafe {
            sys::mlod_mesh_state_write_indices(self.raw.as_ptr(), out.as_mut_ptr().cast(), 4, capacity, &mut count)
        })?;
        Ok(count as usize)
    }
}
