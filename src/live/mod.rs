//! Live scenes for the interactive front ends (`view`, `serve`): a scene file loaded, checked and
//! flattened, or the diagnostic `raytracer check` prints for it (`load`); and a watcher that
//! reloads it when the file or any file it reads changes (`watch`). It knows nothing of windows,
//! pages or renderers.

mod load;
mod snippet;
mod watch;

pub use load::{load, Broken, Loaded, Overrides, Ready};
pub use snippet::camera_snippet;
pub use watch::{spawn_reloader, WatchError, Watcher};
