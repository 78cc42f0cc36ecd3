//! Watching a live scene's files with `notify`, and the thread that reloads the scene when they
//! change. Editors save by writing in place or by writing a new file and renaming it over the
//! old one, so the directories holding the files are watched and events are matched by name.
//! While the scene is broken, a file appearing in those directories (created, or renamed into
//! place) reloads it too: a missing `@include` may be the file that appears next. (Writes to
//! other files there, a log say, do not: they would reload in a loop.)

use super::{load, Loaded, Overrides};
use notify::event::ModifyKind;
use notify::{EventKind, RecursiveMode, Watcher as _};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Events closer together than this are one save (an editor's truncate, write and rename).
const SETTLE: Duration = Duration::from_millis(8);
/// A stream of events that never settles is reloaded after this long all the same.
const SETTLE_MAX: Duration = Duration::from_millis(150);

/// The file watcher could not start or watch a directory.
#[derive(Debug, thiserror::Error)]
#[error("watch: {0}")]
pub struct WatchError(String);

/// What the watcher reacts to.
#[derive(Debug, Default)]
struct Targets {
    /// The files, each as its directory's canonical path joined with its name.
    files: BTreeSet<PathBuf>,
    /// A file appearing in a watched directory counts (the scene is broken).
    any: bool,
}

/// Watches the files of a scene and sends the time of each change.
pub struct Watcher {
    inner: notify::RecommendedWatcher,
    dirs: BTreeSet<PathBuf>,
    targets: Arc<Mutex<Targets>>,
}

impl Watcher {
    /// A watcher that sends the instant of every change of a watched file to `changes`.
    pub fn new(changes: mpsc::Sender<Instant>) -> Result<Watcher, WatchError> {
        let targets = Arc::new(Mutex::new(Targets::default()));
        let seen = targets.clone();
        let inner = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            if matches!(event.kind, EventKind::Access(_)) {
                return;
            }
            let targets = seen.lock().unwrap_or_else(|p| p.into_inner());
            let appears = matches!(
                event.kind,
                EventKind::Create(_) | EventKind::Modify(ModifyKind::Name(_))
            );
            if (targets.any && appears) || event.paths.iter().any(|p| targets.files.contains(p)) {
                let _ = changes.send(Instant::now());
            }
        })
        .map_err(|err| WatchError(err.to_string()))?;
        Ok(Watcher {
            inner,
            dirs: BTreeSet::new(),
            targets,
        })
    }

    /// Watches `files` (and, when `any`, every file appearing in their directories) instead of
    /// what was watched before.
    pub fn watch(&mut self, files: &[PathBuf], any: bool) -> Result<(), WatchError> {
        let mut dirs = BTreeSet::new();
        let mut names = BTreeSet::new();
        for file in files {
            let Some((dir, name)) = split(file) else {
                continue;
            };
            names.insert(dir.join(name));
            dirs.insert(dir);
        }
        for gone in self.dirs.difference(&dirs) {
            let _ = self.inner.unwatch(gone);
        }
        for new in dirs.difference(&self.dirs) {
            self.inner
                .watch(new, RecursiveMode::NonRecursive)
                .map_err(|err| WatchError(format!("{}: {err}", new.display())))?;
        }
        self.dirs = dirs;
        let mut targets = self.targets.lock().unwrap_or_else(|p| p.into_inner());
        *targets = Targets { files: names, any };
        Ok(())
    }
}

/// A file's canonical directory and its name.
fn split(file: &Path) -> Option<(PathBuf, PathBuf)> {
    let name = file.file_name()?;
    let dir = match file.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Some((dir.canonicalize().ok()?, PathBuf::from(name)))
}

/// Waits for the first change and until changes settle; the first change's instant, or None
/// when the watcher is gone.
fn next_save(changes: &Receiver<Instant>) -> Option<Instant> {
    let first = changes.recv().ok()?;
    let deadline = first + SETTLE_MAX;
    loop {
        let wait = SETTLE.min(deadline.saturating_duration_since(Instant::now()));
        match changes.recv_timeout(wait) {
            Ok(_) if Instant::now() < deadline => continue,
            Ok(_) | Err(RecvTimeoutError::Timeout) => return Some(first),
            Err(RecvTimeoutError::Disconnected) => return None,
        }
    }
}

/// Starts the thread that reloads the scene file `path` (first loaded as `first`) whenever a
/// file it read changes, calling `on_load` with each new load and the instant of the change
/// that caused it. The thread lives as long as the process.
pub fn spawn_reloader(
    path: PathBuf,
    overrides: Overrides,
    first: &Loaded,
    mut on_load: impl FnMut(Loaded, Instant) + Send + 'static,
) -> Result<(), WatchError> {
    let (send, changes) = mpsc::channel();
    let mut watcher = Watcher::new(send)?;
    watcher.watch(&first.files, first.outcome.is_err())?;
    std::thread::Builder::new()
        .name("reload".into())
        .spawn(move || {
            while let Some(changed) = next_save(&changes) {
                let loaded = load(&path, &overrides);
                if let Err(err) = watcher.watch(&loaded.files, loaded.outcome.is_err()) {
                    eprintln!("warning: {err}");
                }
                on_load(loaded, changed);
            }
        })
        .map_err(|err| WatchError(err.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_or_a_rename_over_a_watched_file_is_a_change_and_other_files_are_not() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.cfg");
        std::fs::write(&file, "x = 1;").unwrap();
        let (send, changes) = mpsc::channel();
        let mut watcher = Watcher::new(send).unwrap();
        watcher.watch(std::slice::from_ref(&file), false).unwrap();
        let wait = Duration::from_secs(5);
        std::fs::write(dir.path().join("other.txt"), "y").unwrap();
        std::fs::write(&file, "x = 2;").unwrap();
        assert!(changes.recv_timeout(wait).is_ok(), "a write is seen");
        while changes.recv_timeout(Duration::from_millis(100)).is_ok() {}
        std::fs::write(dir.path().join("other.txt"), "z").unwrap();
        assert!(changes.recv_timeout(Duration::from_millis(300)).is_err());
        let temp = dir.path().join("a.cfg.tmp");
        std::fs::write(&temp, "x = 3;").unwrap();
        std::fs::rename(&temp, &file).unwrap();
        assert!(
            changes.recv_timeout(wait).is_ok(),
            "a rename over it is seen"
        );
        while changes.recv_timeout(Duration::from_millis(100)).is_ok() {}
        watcher.watch(std::slice::from_ref(&file), true).unwrap();
        std::fs::write(dir.path().join("other.txt"), "w").unwrap();
        assert!(
            changes.recv_timeout(Duration::from_millis(300)).is_err(),
            "a write elsewhere is no change, even while broken"
        );
        std::fs::write(dir.path().join("new.cfg"), "w").unwrap();
        assert!(
            changes.recv_timeout(wait).is_ok(),
            "a file appears while broken"
        );
    }
}
