//! The Open Image Denoise calls: the CPU device and the `RT` filters that run on it, through
//! the C API that `library` loads. The recommended pipeline is two prefilters, each denoising
//! one auxiliary image alone (OIDN selects its albedo-only and normal-only networks by the
//! images it is given), then the main filter with both as clean guides (`cleanAux`). The
//! `oidn` crate's own `RayTracing` wrapper can do neither step (it always passes a colour image,
//! and sets `cleanAux` under the name `clean_aux`, which OIDN ignores), and its safe types call
//! the library's symbols directly, which would make the program need the library to start. The
//! images are shared with OIDN in place (host memory is the CPU device's own): no copies.

use super::library::{api, Api};
use super::{DenoiseError, Quality};
use oidn::sys::{
    OIDNDevice, OIDNDeviceType_OIDN_DEVICE_TYPE_CPU, OIDNError_OIDN_ERROR_NONE, OIDNFilter,
    OIDNFormat_OIDN_FORMAT_FLOAT3, OIDNQuality_OIDN_QUALITY_BALANCED,
    OIDNQuality_OIDN_QUALITY_FAST, OIDNQuality_OIDN_QUALITY_HIGH,
};
use std::ffi::{c_char, CStr};
use std::ptr;

/// An auxiliary feature image to prefilter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aux {
    Albedo,
    Normal,
}

/// OIDN's CPU device, released when dropped.
pub struct Cpu {
    api: &'static Api,
    device: OIDNDevice,
}

impl Cpu {
    /// Loads the library if need be, then creates and commits the CPU device: this is where
    /// OIDN loads its CPU device module, so a library or module missing at run time is
    /// reported here.
    pub fn open() -> Result<Cpu, DenoiseError> {
        let unavailable = |message| DenoiseError::Unavailable { message };
        let api = api().map_err(unavailable)?;
        // SAFETY: a C call with no preconditions; a null device reports its error on the null
        // device.
        let device = unsafe { (api.new_device)(OIDNDeviceType_OIDN_DEVICE_TYPE_CPU) };
        if device.is_null() {
            let message = error(api, ptr::null_mut())
                .unwrap_or_else(|| "no CPU device was created".to_string());
            return Err(unavailable(format!(
                "{message}: its CPU device module, libOpenImageDenoise_device_cpu.so beside the \
                 library, is missing, cannot be loaded, or does not support this processor"
            )));
        }
        let cpu = Cpu { api, device };
        // SAFETY: the device is live and not yet committed.
        unsafe { (api.commit_device)(device) };
        match error(api, device) {
            Some(message) => Err(unavailable(message)),
            None => Ok(cpu),
        }
    }

    /// Denoises an albedo or normal image in place with the `RT` filter's network for that
    /// image alone, so that the main filter can treat it as clean (`cleanAux`).
    pub fn prefilter(
        &self,
        aux: Aux,
        image: &mut [[f32; 3]],
        (width, height): (usize, usize),
        quality: Quality,
    ) -> Result<(), DenoiseError> {
        let filter = self.new_filter(quality)?;
        let name = match aux {
            Aux::Albedo => c"albedo",
            Aux::Normal => c"normal",
        };
        let ptr = image.as_mut_ptr();
        // SAFETY: `image` holds width × height float3 pixels (checked by the caller) and
        // outlives the filter, which is released before this function returns.
        unsafe {
            filter.image(name, ptr, width, height);
            filter.image(c"output", ptr, width, height);
        }
        self.run(&filter)
    }

    /// Denoises the HDR `color` into `out` with the (prefiltered) `albedo` and `normal` as clean
    /// guides.
    pub fn filter(
        &self,
        color: &[[f32; 3]],
        albedo: &[[f32; 3]],
        normal: &[[f32; 3]],
        out: &mut [[f32; 3]],
        (width, height): (usize, usize),
        quality: Quality,
    ) -> Result<(), DenoiseError> {
        let filter = self.new_filter(quality)?;
        // SAFETY: every image holds width × height float3 pixels (checked by the caller) and
        // outlives the filter; OIDN only reads the inputs, though its API takes `*mut`.
        unsafe {
            filter.image(c"color", color.as_ptr().cast_mut(), width, height);
            filter.image(c"albedo", albedo.as_ptr().cast_mut(), width, height);
            filter.image(c"normal", normal.as_ptr().cast_mut(), width, height);
            filter.image(c"output", out.as_mut_ptr(), width, height);
            filter.flag(c"hdr", true);
            filter.flag(c"cleanAux", true);
        }
        self.run(&filter)
    }

    /// A new `RT` filter of `quality` on this device.
    fn new_filter(&self, quality: Quality) -> Result<Filter, DenoiseError> {
        // SAFETY: the device is live and committed.
        let handle = unsafe { (self.api.new_filter)(self.device, c"RT".as_ptr()) };
        if handle.is_null() {
            return Err(self.failed("the RT filter could not be created"));
        }
        let filter = Filter {
            api: self.api,
            handle,
        };
        let level = match quality {
            Quality::High => OIDNQuality_OIDN_QUALITY_HIGH,
            Quality::Balanced => OIDNQuality_OIDN_QUALITY_BALANCED,
            Quality::Fast => OIDNQuality_OIDN_QUALITY_FAST,
        };
        // SAFETY: the filter is live and not running.
        unsafe { (self.api.set_int)(filter.handle, c"quality".as_ptr(), level) };
        Ok(filter)
    }

    /// Commits and executes `filter`, then reports the device's error if any.
    fn run(&self, filter: &Filter) -> Result<(), DenoiseError> {
        // SAFETY: the filter is live on this device; its images were set by `Filter::image`,
        // whose callers keep them valid until this returns.
        unsafe {
            (self.api.commit_filter)(filter.handle);
            (self.api.execute_filter)(filter.handle);
        }
        match error(self.api, self.device) {
            Some(message) => Err(DenoiseError::Failed { message }),
            None => Ok(()),
        }
    }

    /// The device's pending error, or `what` when it recorded none.
    fn failed(&self, what: &str) -> DenoiseError {
        DenoiseError::Failed {
            message: error(self.api, self.device).unwrap_or_else(|| what.to_string()),
        }
    }
}

impl Drop for Cpu {
    fn drop(&mut self) {
        // SAFETY: the device is live and owned by this value; its filters, which hold no
        // reference to it here, are released before it (they never outlive a call).
        unsafe { (self.api.release_device)(self.device) }
    }
}

/// An `RT` filter, released when dropped.
struct Filter {
    api: &'static Api,
    handle: OIDNFilter,
}

impl Filter {
    /// Shares the float3 image at `data` with the filter under `name`.
    ///
    /// # Safety
    /// `data` must point to `width × height` float3 pixels that stay valid, and are not
    /// otherwise written, until the filter has run.
    unsafe fn image(&self, name: &CStr, data: *mut [f32; 3], width: usize, height: usize) {
        let format = OIDNFormat_OIDN_FORMAT_FLOAT3;
        unsafe {
            (self.api.shared_image)(
                self.handle,
                name.as_ptr(),
                data.cast(),
                format,
                width,
                height,
                0,
                0,
                0,
            )
        }
    }

    /// Sets a boolean parameter of the filter.
    ///
    /// # Safety
    /// The filter must not be running.
    unsafe fn flag(&self, name: &CStr, value: bool) {
        unsafe { (self.api.set_bool)(self.handle, name.as_ptr(), value) }
    }
}

impl Drop for Filter {
    fn drop(&mut self) {
        // SAFETY: the handle is live and owned by this value.
        unsafe { (self.api.release_filter)(self.handle) }
    }
}

/// The error pending on `device` (the null device for errors of device creation), cleared by
/// reading it; None when there is none.
fn error(api: &Api, device: OIDNDevice) -> Option<String> {
    let mut message: *const c_char = ptr::null();
    // SAFETY: `device` is live or null; OIDN writes a pointer to a string it owns.
    let code = unsafe { (api.device_error)(device, &mut message) };
    if code == OIDNError_OIDN_ERROR_NONE {
        return None;
    }
    let text = if message.is_null() {
        String::new()
    } else {
        // SAFETY: a non-null message is a NUL-terminated string valid until the next call.
        unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned()
    };
    Some(if text.is_empty() {
        format!("OIDN error {code}")
    } else {
        text
    })
}
