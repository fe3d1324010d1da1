//! An immutable character asset (mlod_asset).
use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr::NonNull;

use crate::error::{check, logger, need, Error, ErrorKind, Result};
use mlod_sys as sys;

pub use sys::mlod_asset_info as AssetInfo;

/// Skeleton, skinned mesh and clips. Immutable: mlod.h allows any number of threads to use
/// it at once, hence Send and Sync.
pub struct Asset {
    raw: NonNull<sys::mlod_asset>,
    info: AssetInfo,
}

unsafe impl Send for Asset {}
unsafe impl Sync for Asset {}

/// A path as the C API takes it (UTF-8 bytes on Unix, as given); a NUL inside is refused
/// naming `call`.
pub(crate) fn path_to_cstring(path: &Path, call: &'static str) -> Result<CString> {
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = path.to_string_lossy().into_owned().into_bytes();
    CString::new(bytes).map_err(|_| Error {
        kind: ErrorKind::InvalidArgument,
        call,
        message: format!("{}: the path contains a NUL byte", path.display()),
    })
}

impl Asset {
    /// Load a .gltf, .glb or .bvh file.
    pub fn load<P: AsRef<Path>>(path: P) -> Result<Asset> {
        let path = path_to_cstring(path.as_ref(), "mlod_asset_load")?;
        let mut desc = <sys::mlod_asset_load_desc as sys::Sized32>::init();
        desc.path = path.as_ptr();
        desc.logger = logger();
        let mut raw = std::ptr::null_mut();
        check("mlod_asset_load", || unsafe { sys::mlod_asset_load(&desc, sys::MLOD_HEADER_VERSION, &mut raw) })?;
        let raw = NonNull::new(raw).expect("mlod_asset_load returned MLOD_OK and no asset");
        let mut asset = Asset { raw, info: <AssetInfo as sys::Sized32>::init() };
        let raw = asset.raw();
        check("mlod_asset_get_info", || unsafe { sys::mlod_asset_get_info(raw, &mut asset.info) })?;
        Ok(asset)
    }

    pub(crate) fn raw(&self) -> *mut sys::mlod_asset {
        self.raw.as_ptr()
    }

    pub fn info(&self) -> &AssetInfo {
        &self.info
    }

    pub fn joint_name(&self, joint: u32) -> Result<String> {
        let mut name = std::ptr::null();
        check("mlod_asset_get_joint_name", || unsafe { sys::mlod_asset_get_joint_name(self.raw(), joint, &mut name) })?;
        Ok(unsafe { CStr::from_ptr(name) }.to_string_lossy().into_owned())
    }

    pub fn find_clip(&self, name: &str) -> Result<u32> {
        let name = CString::new(name).map_err(|_| Error {
            kind: ErrorKind::InvalidArgument,
            call: "mlod_asset_find_clip",
            message: "the name contains a NUL byte".to_string(),
        })?;
        let mut clip = 0;
        check("mlod_asset_find_clip", || unsafe { sys::mlod_asset_find_clip(self.raw(), name.as_ptr(), &mut clip) })?;
        Ok(clip)
    }

    /// Parent of every joint (-1 for roots) into `out` (at least joint_count entries).
    pub fn joint_parents(&self, out: &mut [i32]) -> Result<()> {
        need("mlod_asset_get_joint_parents", "out", out.len(), self.info.joint_count as usize)?;
        check("mlod_asset_get_joint_parents", || unsafe {
            sys::mlod_asset_get_joint_parents(self.raw(), out.as_mut_ptr(), self.info.joint_count)
        })
    }

    /// Triangle-list indices of the source mesh (at least 3 * triangle_count entries).
    pub fn mesh_indices(&self, out: &mut [u32]) -> Result<()> {
        let count = 3 * self.info.triangle_count;
        need("mlod_asset_get_mesh_indices", "out", out.len(), count as usize)?;
        check("mlod_asset_get_mesh_indices", || unsafe {
            sys::mlod_asset_get_mesh_indices(self.raw(), out.as_mut_ptr(), count)
        })
    }
}

impl Drop for Asset {
    fn drop(&mut self) {
        // Every borrower (context, layer) is gone: the borrow checker saw to it.
        unsafe { sys::mlod_asset_destroy(self.raw()) };
    }
}
