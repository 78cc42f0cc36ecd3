//! The render thread: progressive accumulation through the facade, a band of rows at a time,
//! each request sized to a small time budget so that the window follows the mouse and a new
//! camera or scene is answered at once. Bands are sent to the window as they finish (on a CPU
//! the image fills in as tiles finish; on a GPU a band is usually the whole image). Samples are
//! absolute indices: the samples `[a, b)` of a pixel are the render's, whatever the bands.

use crate::layout::{CameraRecord, SceneBuffers, SceneHeader};
use crate::render::{Progress, Region, Rendered, Renderer, Request};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// A request aims at this long, so a change waits at most about that.
pub const REQUEST_BUDGET: Duration = Duration::from_millis(30);

/// What the window asks the thread to render.
#[derive(Clone)]
pub struct Job {
    /// Grows with every change; bands of an older epoch are dropped by the window.
    pub epoch: u64,
    /// A new scene to render (taken by the thread).
    pub scene: Option<Arc<SceneBuffers>>,
    pub header: SceneHeader,
    pub camera: CameraRecord,
    /// Samples per pixel to accumulate, then pause.
    pub target: u32,
    pub paused: bool,
    /// Gather the feature buffers too (for the denoiser).
    pub features: bool,
    pub quit: bool,
}

/// A band rendered.
pub struct Band {
    pub epoch: u64,
    pub rendered: Rendered,
    /// Samples per pixel every pixel holds once this band is added.
    pub complete: u32,
}

/// The job and its signal, shared by the window and the thread.
pub struct Shared {
    job: Mutex<Job>,
    changed: Condvar,
    /// The progress of the request in flight, to cancel it on a change.
    progress: Mutex<Arc<Progress>>,
}

impl Shared {
    pub fn new(job: Job) -> Arc<Shared> {
        Arc::new(Shared {
            job: Mutex::new(job),
            changed: Condvar::new(),
            progress: Mutex::new(Arc::new(Progress::new())),
        })
    }

    /// Changes the job and wakes the thread; a change of epoch cancels the request in flight.
    pub fn update(&self, change: impl FnOnce(&mut Job)) {
        let mut job = self.job.lock().unwrap_or_else(|p| p.into_inner());
        let epoch = job.epoch;
        change(&mut job);
        if job.epoch != epoch {
            self.progress
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .cancel();
        }
        drop(job);
        self.changed.notify_all();
    }
}

/// The thread's own state between requests.
struct Cursor {
    epoch: u64,
    width: u32,
    height: u32,
    /// Samples every pixel holds.
    done: u32,
    /// The next band's first row, within the current pass.
    row: u32,
    /// Samples of the current pass (every band of a pass traces the same ones).
    pass: u32,
    /// Paths the next request may trace (adapted to the budget).
    paths: u64,
}

/// Runs the thread until the job says quit: `open` makes a renderer of a scene; `send` hands a
/// band to the window (false when the window is gone); `report` tells of an error.
pub fn run(
    shared: &Shared,
    mut open: impl FnMut(&SceneBuffers) -> Result<Renderer, String>,
    mut send: impl FnMut(Band) -> bool,
    mut report: impl FnMut(String),
) {
    let mut renderer: Option<Renderer> = None;
    let mut cursor = Cursor {
        epoch: u64::MAX,
        width: 0,
        height: 0,
        done: 0,
        row: 0,
        pass: 1,
        paths: 4096,
    };
    loop {
        let (job, progress) = {
            let mut job = shared.job.lock().unwrap_or_else(|p| p.into_inner());
            // Paused, nothing renders, not even a change's first band (Space holds the
            // image); otherwise a change or an unfinished accumulation goes on.
            while !job.quit
                && (job.paused || (job.epoch == cursor.epoch && cursor.done >= job.target))
            {
                job = shared.changed.wait(job).unwrap_or_else(|p| p.into_inner());
            }
            if job.quit {
                return;
            }
            let scene = job.scene.take();
            let snapshot = job.clone();
            drop(job);
            if let Some(scene) = scene {
                renderer = match open(&scene) {
                    Ok(r) => Some(r),
                    Err(err) => {
                        report(err);
                        None
                    }
                };
            }
            let fresh = Arc::new(Progress::new());
            *shared.progress.lock().unwrap_or_else(|p| p.into_inner()) = fresh.clone();
            (snapshot, fresh)
        };
        let Some(renderer) = renderer.as_mut() else {
            cursor.epoch = job.epoch;
            cursor.done = job.target;
            continue;
        };
        if job.epoch != cursor.epoch {
            renderer.set_view(&job.header, &job.camera);
            cursor = Cursor {
                epoch: job.epoch,
                width: job.header.width,
                height: job.header.height,
                done: 0,
                row: 0,
                pass: 1,
                paths: cursor.paths,
            };
        }
        match render_band(renderer, &mut cursor, &job, &progress) {
            Ok(Some(band)) => {
                if !send(band) {
                    return;
                }
            }
            Ok(None) => {}
            Err(err) => {
                report(err);
                cursor.done = job.target;
            }
        }
    }
}

/// Renders the next band of the cursor's pass; None when cancelled.
fn render_band(
    renderer: &mut Renderer,
    cursor: &mut Cursor,
    job: &Job,
    progress: &Progress,
) -> Result<Option<Band>, String> {
    let width = u64::from(cursor.width);
    let pixels = width * u64::from(cursor.height);
    // Whole passes of several samples when the budget holds more than the image, else rows.
    if cursor.row == 0 {
        cursor.pass = (cursor.paths / pixels).clamp(1, u64::from(job.target - cursor.done)) as u32;
    }
    let samples = cursor.pass;
    let rows = (cursor.paths / (width * u64::from(samples)))
        .clamp(1, u64::from(cursor.height - cursor.row)) as u32;
    let request = Request {
        samples: cursor.done..cursor.done + samples,
        region: Region {
            x: 0,
            y: cursor.row,
            width: cursor.width,
            height: rows,
        },
        features: job.features,
    };
    let start = Instant::now();
    let rendered = renderer
        .render(&request, progress)
        .map_err(|err| err.to_string())?;
    if rendered.cancelled {
        return Ok(None);
    }
    adapt(&mut cursor.paths, request.paths(), start.elapsed());
    cursor.row += rows;
    if cursor.row >= cursor.height {
        cursor.row = 0;
        cursor.done += samples;
    }
    let complete = cursor.done;
    Ok(Some(Band {
        epoch: cursor.epoch,
        rendered,
        complete,
    }))
}

/// Sizes the next request from the time the last took: towards `REQUEST_BUDGET`, at most
/// doubling or halving at once.
fn adapt(paths: &mut u64, traced: u64, took: Duration) {
    let rate = traced as f64 / took.as_secs_f64().max(1e-6);
    let wanted = (rate * REQUEST_BUDGET.as_secs_f64()) as u64;
    *paths = wanted.clamp(*paths / 2, *paths * 2).clamp(64, 1 << 26);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_request_size_follows_the_budget_in_steps() {
        let mut paths = 1000;
        adapt(&mut paths, 1000, Duration::from_millis(1));
        assert_eq!(paths, 2000, "at most doubled");
        adapt(&mut paths, 2000, Duration::from_millis(60));
        assert_eq!(paths, 1000);
        adapt(&mut paths, 1000, Duration::from_millis(30));
        assert_eq!(paths, 1000);
    }
}
