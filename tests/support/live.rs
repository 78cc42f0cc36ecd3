//! What the tests of the interactive front ends share (`tests/serve.rs`, `tests/view.rs`): the
//! binary run as a child that is killed when the test ends, however it ends; a scene file in a
//! temporary directory that a test edits as a user would; waiting for a file the front end
//! writes (a report, a snapshot) with a deadline; and the CPU render of the same scene.
#![allow(dead_code)]

use raytracer::film::Film;
use raytracer::live::{self, Overrides};
use raytracer::render::{CpuRenderer, Progress, Region, Request};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A child process, killed and reaped on drop, whose stderr is collected as it comes.
pub struct Running {
    pub child: Child,
    pub stderr: Arc<Mutex<String>>,
}

impl Running {
    /// Starts `command` with stderr collected (stdout is the caller's to set).
    pub fn start(mut command: Command) -> Running {
        command.stderr(Stdio::piped());
        let mut child = command
            .spawn()
            .unwrap_or_else(|err| panic!("cannot start {command:?}: {err}"));
        let stderr = Arc::new(Mutex::new(String::new()));
        collect(child.stderr.take().expect("piped stderr"), stderr.clone());
        Running { child, stderr }
    }

    /// What the child wrote on stderr so far.
    pub fn stderr(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// Panics when the child has exited, with its status and stderr.
    pub fn assert_running(&mut self, what: &str) {
        if let Ok(Some(status)) = self.child.try_wait() {
            panic!("{what} exited ({status}); its stderr:\n{}", self.stderr());
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn collect(stderr: ChildStderr, into: Arc<Mutex<String>>) {
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            let mut text = into.lock().unwrap();
            text.push_str(&line);
            text.push('\n');
        }
    });
}

/// The project's binary.
pub fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_raytracer"))
}

/// Waits until `ready` returns Some, at most `timeout`, checking `child` is still running.
pub fn wait_for<T>(
    child: &mut Running,
    what: &str,
    timeout: Duration,
    mut ready: impl FnMut() -> Option<T>,
) -> T {
    let start = Instant::now();
    loop {
        if let Some(value) = ready() {
            return value;
        }
        child.assert_running(what);
        if start.elapsed() > timeout {
            panic!(
                "{what}: nothing after {timeout:?}; the child's stderr:\n{}",
                child.stderr()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The files `NNNN.json` of `dir` in order, each read as JSON with the path of its `NNNN`.
pub fn numbered(dir: &Path) -> Vec<(PathBuf, serde_json::Value)> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .collect();
    found.sort();
    found
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.with_extension(""), serde_json::from_str(&text).unwrap())
        })
        .collect()
}

/// The CPU render of the scene file `path` with `overrides`, samples `[0, spp)`.
pub fn cpu_film(path: &Path, overrides: &Overrides) -> Film {
    let loaded = live::load(path, overrides);
    let ready = loaded
        .outcome
        .unwrap_or_else(|broken| panic!("{}", broken.report));
    let header = ready.buffers.header;
    let renderer = CpuRenderer::new(ready.buffers, Some(2)).unwrap();
    let request = Request {
        samples: 0..header.samples,
        region: Region::full(header.width, header.height),
        features: false,
    };
    renderer.render(&request, &Progress::new()).unwrap().film
}

/// Replaces `from` by `to` in the file `path` (once; it must be there), as an editor saves.
pub fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{} has no {from:?}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}
