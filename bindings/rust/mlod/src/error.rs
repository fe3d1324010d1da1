//! Errors: every failing call is an `Err(Error)` with the result code as an enum and the
//! message the library logged on this thread (it names the file or the argument).
use std::cell::RefCell;
use std::ffi::CStr;
use std::fmt;
use std::os::raw::{c_char, c_void};

use mlod_sys as sys;

/// mlod_result values, plus `Other` for a code this binding does not know.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    InvalidArgument,
    InvalidHandle,
    OutOfMemory,
    VersionMismatch,
    FileNotFound,
    Io,
    InvalidFormat,
    InvalidData,
    Unsupported,
    NotFound,
    LimitExceeded,
    CallOrder,
    Internal,
    Other(i32),
}

impl ErrorKind {
    pub fn from_code(code: i32) -> ErrorKind {
        match code {
            sys::MLOD_ERROR_INVALID_ARGUMENT => ErrorKind::InvalidArgument,
            sys::MLOD_ERROR_INVALID_HANDLE => ErrorKind::InvalidHandle,
            sys::MLOD_ERROR_OUT_OF_MEMORY => ErrorKind::OutOfMemory,
            sys::MLOD_ERROR_VERSION_MISMATCH => ErrorKind::VersionMismatch,
            sys::MLOD_ERROR_FILE_NOT_FOUND => ErrorKind::FileNotFound,
            sys::MLOD_ERROR_IO => ErrorKind::Io,
            sys::MLOD_ERROR_INVALID_FORMAT => ErrorKind::InvalidFormat,
            sys::MLOD_ERROR_INVALID_DATA => ErrorKind::InvalidData,
            sys::MLOD_ERROR_UNSUPPORTED => ErrorKind::Unsupported,
            sys::MLOD_ERROR_NOT_FOUND => ErrorKind::NotFound,
            sys::MLOD_ERROR_LIMIT_EXCEEDED => ErrorKind::LimitExceeded,
            sys::MLOD_ERROR_CALL_ORDER => ErrorKind::CallOrder,
            sys::MLOD_ERROR_INTERNAL => ErrorKind::Internal,
            other => ErrorKind::Other(other),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub kind: ErrorKind,
    /// The C function that failed (or the binding's check that refused the call).
    pub call: &'static str,
    pub message: String,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} failed ({:?}): {}", self.call, self.kind, self.message)
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

thread_local! {
    // The library logs on the thread of the failing call, before it returns.
    static LAST_ERROR: RefCell<String> = RefCell::new(String::new());
}

pub(crate) unsafe extern "C" fn log_hook(level: i32, message: *const c_char, _user: *mut c_void) {
    if message.is_null() || level > sys::MLOD_LOG_WARNING {
        return;
    }
    let text = CStr::from_ptr(message).to_string_lossy().into_owned();
    let _ = LAST_ERROR.try_with(|last| {
        let mut last = last.borrow_mut();
        if level == sys::MLOD_LOG_ERROR || last.is_empty() {
            *last = text;
        }
    });
}

pub(crate) fn logger() -> sys::mlod_logger {
    sys::mlod_logger { log: Some(log_hook), user_data: std::ptr::null_mut() }
}

/// Run one C call; a non-zero result becomes an Error with this thread's logged message.
pub(crate) fn check<F: FnOnce() -> i32>(call: &'static str, f: F) -> Result<()> {
    LAST_ERROR.with(|last| last.borrow_mut().clear());
    let code = f();
    if code == sys::MLOD_OK {
        return Ok(());
    }
    let mut message = LAST_ERROR.with(|last| std::mem::take(&mut *last.borrow_mut()));
    if message.is_empty() {
        message = unsafe { CStr::from_ptr(sys::mlod_result_string(code)) }.to_string_lossy().into_owned();
    }
    Err(Error { kind: ErrorKind::from_code(code), call, message })
}

/// A buffer the caller passed is too small: refused before the library is called.
pub(crate) fn need(call: &'static str, what: &str, have: usize, want: usize) -> Result<()> {
    if have >= want {
        Ok(())
    } else {
        Err(Error {
            kind: ErrorKind::InvalidArgument,
            call,
            message: format!("{}: {} elements, need at least {}", what, have, want),
        })
    }
}
