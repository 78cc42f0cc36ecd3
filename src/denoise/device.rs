//! The Open Image Denoise calls: the CPU device (the `oidn` crate's `Device`) and the `RT`
//! filters that run on it. The filters are set up through the crate's raw bindings
//! (`oidn::sys`), because its `RayTracing` wrapper can do neither step of the recommended
//! pipeline: it always passes a colour image, so an auxiliary image cannot be prefiltered on
//! its own (OIDN selects its albedo-only and normal-only networks by the images given), and it
//! sets `cleanAux` under the name `clean_aux`, which OIDN ignores. The images are shared with
//! OIDN in place (host memory is the CPU device's own), so no copies are made.

use super::DenoiseError;
use oidn::sys::*;
use std::ffi::CStr;

/// An auxiliary feature image to prefilter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aux {
    Albedo,
    Normal,
}

/// OIDN's CPU device.
pub struct Cpu {
    device: oidn::Device,
}

impl Cpu {
    /// Creates and commits the CPU device. This is where OIDN loads its CPU device module, so
    /// a module or library missing at run time is reported here.
    pub fn open() -> Result<Cpu, DenoiseError> {
        match oidn::Device::cpu() {
            Ok(device) => Ok(Cpu { device }),
            Err(err) => Err(DenoiseError::Unavailable {
                message: describe(&err),
            }),
        }
    }

    /// Denoises an albedo or normal image in place with the `RT` filter's network for that
    /// image alone, so that the main filter can treat it as clean (`cleanAux`).
    pub fn prefilter(
        &self,
        aux: Aux,
        image: &mut [[f32; 3]],
        width: usize,
        height: usize,
    ) -> Result<(), DenoiseError> {
        let filter = Filter::new(&self.device)?;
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
        filter.run(&self.device)
    }

    /// Denoises the HDR `color` into `out` with the (prefiltered) `albedo` and `normal` as clean
    /// guides.
    pub fn filter(
        &self,
        color: &[[f32; 3]],
        albedo: &[[f32; 3]],
        normal: &[[f32; 3]],
        out: &mut [[f32; 3]],
        width: usize,
        height: usize,
    ) -> Result<(), DenoiseError> {
        let filter = Filter::new(&self.device)?;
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
        filter.run(&self.device)
    }
}

/// An `RT` filter, released when dropped.
struct Filter(OIDNFilter);

impl Filter {
    fn new(device: &oidn::Device) -> Result<Filter, DenoiseError> {
        // SAFETY: the device is committed (oidn::Device guarantees it) and outlives the filter.
        let handle = unsafe { oidnNewFilter(device.raw(), c"RT".as_ptr()) };
        if handle.is_null() {
            return Err(failed(device, "the RT filter could not be created"));
        }
        Ok(Filter(handle))
    }

    /// Shares the float3 image at `data` with the filter under `name`.
    ///
    /// # Safety
    /// `data` must point to `width × height` float3 pixels that stay valid, and are not
    /// otherwise written, until the filter has run.
    unsafe fn image(&self, name: &CStr, data: *mut [f32; 3], width: usize, height: usize) {
        unsafe {
            oidnSetSharedFilterImage(
                self.0,
                name.as_ptr(),
                data.cast(),
                OIDNFormat_OIDN_FORMAT_FLOAT3,
                width,
                height,
                0,
                0,
                0,
            );
        }
    }

    /// Sets a boolean parameter of the filter.
    ///
    /// # Safety
    /// The filter must not be running.
    unsafe fn flag(&self, name: &CStr, value: bool) {
        unsafe { oidnSetFilterBool(self.0, name.as_ptr(), value) }
    }

    /// Commits and executes the filter, then reports the device's error if any.
    fn run(&self, device: &oidn::Device) -> Result<(), DenoiseError> {
        // SAFETY: the handle is a live filter of `device`; its images were set by `image`,
        // whose callers keep them valid until this returns.
        unsafe {
            oidnCommitFilter(self.0);
            oidnExecuteFilter(self.0);
        }
        device.get_error().map_err(|err| DenoiseError::Failed {
            message: describe(&err),
        })
    }
}

impl Drop for Filter {
    fn drop(&mut self) {
        // SAFETY: the handle is live and owned by this value.
        unsafe { oidnReleaseFilter(self.0) }
    }
}

/// The device's pending error, or `what` when it recorded none.
fn failed(device: &oidn::Device, what: &str) -> DenoiseError {
    DenoiseError::Failed {
        message: match device.get_error() {
            Err(err) => describe(&err),
            Ok(()) => what.to_string(),
        },
    }
}

/// An OIDN error as one phrase: its message, or its kind when the message is empty.
fn describe(err: &oidn::Error) -> String {
    if err.message().is_empty() {
        err.kind().as_str().to_string()
    } else {
        format!("{}: {}", err.kind().as_str(), err.message())
    }
}
