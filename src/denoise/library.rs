//! Open Image Denoise's C API, loaded when a denoiser is first asked for rather than when the
//! program starts: a binary built with the `denoise` feature then runs every command without
//! the library, and `--denoise` without it is one clear error instead of the dynamic loader's
//! refusal to start the program at all.
//!
//! The functions' types are the `oidn` crate's declarations (`oidn::sys`, checked at compile
//! time below); they are looked up by name in `libOpenImageDenoise.so.2`, which the loader finds
//! through the rpath to the build's `$OIDN_DIR/lib` (build.rs), `LD_LIBRARY_PATH` or the system's
//! directories. `RAYTRACER_OIDN_LIBRARY` names another file to load instead.

use oidn::sys::{OIDNDevice, OIDNDeviceType, OIDNError, OIDNFilter, OIDNFormat};
use std::ffi::{c_char, c_int, c_void};
use std::sync::OnceLock;

/// The library's name as the loader searches for it (its soname).
pub const LIBRARY: &str = "libOpenImageDenoise.so.2";

/// The environment variable naming a library file to load instead of `LIBRARY`.
pub const LIBRARY_VARIABLE: &str = "RAYTRACER_OIDN_LIBRARY";

/// Declares `Api`, a table of the named C functions, and checks each type against the crate's
/// declaration of the same function (a mismatch fails to compile). The checks only take the
/// functions' types: nothing refers to the crate's symbols, so the binary does not link them.
macro_rules! api {
    ($($field:ident: $symbol:ident($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The C functions this program calls, resolved in the loaded library.
        pub struct Api {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
            _library: libloading::Library,
        }

        $(const _: unsafe extern "C" fn($($arg),*) $(-> $ret)? = oidn::sys::$symbol;)*

        impl Api {
            /// Resolves every function in `library`.
            fn resolve(library: libloading::Library) -> Result<Api, String> {
                // SAFETY: each symbol is looked up with the type the library's header (through
                // the crate's bindings, checked above) gives it.
                unsafe {
                    Ok(Api {
                        $($field: *library
                            .get(concat!(stringify!($symbol), "\0").as_bytes())
                            .map_err(|err| format!("{}: {err}", stringify!($symbol)))?,)*
                        _library: library,
                    })
                }
            }
        }
    };
}

api! {
    new_device: oidnNewDevice(OIDNDeviceType) -> OIDNDevice;
    commit_device: oidnCommitDevice(OIDNDevice);
    release_device: oidnReleaseDevice(OIDNDevice);
    device_error: oidnGetDeviceError(OIDNDevice, *mut *const c_char) -> OIDNError;
    new_filter: oidnNewFilter(OIDNDevice, *const c_char) -> OIDNFilter;
    release_filter: oidnReleaseFilter(OIDNFilter);
    shared_image: oidnSetSharedFilterImage(
        OIDNFilter, *const c_char, *mut c_void, OIDNFormat, usize, usize, usize, usize, usize
    );
    set_bool: oidnSetFilterBool(OIDNFilter, *const c_char, bool);
    set_int: oidnSetFilterInt(OIDNFilter, *const c_char, c_int);
    commit_filter: oidnCommitFilter(OIDNFilter);
    execute_filter: oidnExecuteFilter(OIDNFilter);
}

/// The loaded API, loading the library on the first call; the error says which file could not
/// be loaded and why.
pub fn api() -> Result<&'static Api, String> {
    static API: OnceLock<Result<Api, String>> = OnceLock::new();
    API.get_or_init(load).as_ref().map_err(Clone::clone)
}

fn load() -> Result<Api, String> {
    let name = std::env::var_os(LIBRARY_VARIABLE)
        .filter(|v| !v.is_empty())
        .unwrap_or_else(|| LIBRARY.into());
    // SAFETY: loading runs the library's initialisers; Open Image Denoise's have no
    // preconditions.
    let library = unsafe { libloading::Library::new(&name) }
        .map_err(|err| format!("cannot load {}: {err}", name.to_string_lossy()))?;
    Api::resolve(library)
}
