//! The scene the server serves, as the reloader leaves it: a generation that grows with every
//! load, the last scene that loaded (its buffers as one blob of the bytes the native renderer
//! uploads, and its camera), and the diagnostic when the latest load failed. Event streams wait
//! on it for the next generation.

use crate::gpu::pipeline::{BindingKind, SCENE_BINDINGS};
use crate::gpu::records;
use crate::gpu::upload::{environment_bytes, texel_bytes, texel_extent};
use crate::layout::variant::Variant;
use crate::layout::{self, CameraRecord, SceneBuffers, SceneHeader};
use crate::live::{Loaded, Ready};
use crate::scene::{Camera, MAX_RESOLUTION};
use serde_json::{json, Value};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// A scene that loaded, ready to send.
#[derive(Debug)]
pub struct Good {
    /// The generation it was loaded in.
    pub generation: u64,
    pub camera: Camera,
    pub header: SceneHeader,
    /// Every group-0 buffer in binding order, each as uploaded (empty ones padded).
    pub blob: Vec<u8>,
    /// (offset, size) of each binding's bytes in `blob`.
    pub parts: Vec<(usize, usize)>,
    /// The environment texture's width and height in texels (its RGBA32F rows are the part
    /// before the last of `blob`).
    pub environment: (u32, u32),
    /// The image textures' atlas's width and height in texels (its rows are the last part).
    pub texels: (u32, u32),
    /// Each record table's texture (bindings 2 to 7): texels a row, rows, layers.
    pub tables: Vec<(u32, u32, u32)>,
    /// The kernel the scene needs: `/api/kernel` writes it for the page as the native renderer
    /// builds it.
    pub variant: Variant,
}

impl Good {
    fn new(generation: u64, ready: &Ready) -> Good {
        let (blob, parts, tables) = blob(&ready.buffers);
        let (width, height, _) = environment_bytes(&ready.buffers);
        Good {
            generation,
            camera: ready.scene.camera.clone(),
            header: ready.buffers.header,
            blob,
            parts,
            environment: (width, height),
            texels: texel_extent(&ready.buffers.texels),
            tables,
            variant: Variant::of(&ready.buffers),
        }
    }

    /// The scene's camera moved to `view`.
    pub fn camera(&self, view: &View) -> Camera {
        let mut camera = self.camera.clone();
        camera.look_from = view.from.into();
        camera.look_at = view.at.into();
        camera.up = view.up.into();
        camera.vfov_degrees = view.vfov;
        camera.resize(Some(view.width), Some(view.height), MAX_RESOLUTION);
        camera
    }

    /// The header and camera records of this scene seen from `view`, as bytes.
    pub fn view_bytes(&self, view: &View) -> Result<Vec<u8>, String> {
        let camera = self.camera(view);
        let record: CameraRecord =
            layout::camera::camera_record(&camera).map_err(|err| err.to_string())?;
        let header = SceneHeader {
            width: camera.width,
            height: camera.height,
            ..self.header
        };
        let mut bytes = bytemuck::bytes_of(&header).to_vec();
        bytes.extend_from_slice(bytemuck::bytes_of(&record));
        Ok(bytes)
    }
}

/// A camera the page asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub from: [f32; 3],
    pub at: [f32; 3],
    pub up: [f32; 3],
    pub vfov: f32,
    pub width: u32,
    pub height: u32,
}

/// The group-0 bindings of `buffers` in binding order as one blob (the uniforms, the record
/// tables' texels, then the textures' texels), each one's place in it, and each table's
/// texture size (texels a row, rows, layers). Each table is regrouped and appended in turn, so
/// that the host holds the blob and one table's copy at most.
#[allow(clippy::type_complexity)]
fn blob(buffers: &SceneBuffers) -> (Vec<u8>, Vec<(usize, usize)>, Vec<(u32, u32, u32)>) {
    let mut blob = Vec::new();
    let mut places = Vec::new();
    let mut append = |part: &[u8]| {
        places.push((blob.len(), part.len()));
        blob.extend_from_slice(part);
    };
    append(bytemuck::bytes_of(&buffers.header));
    append(bytemuck::bytes_of(&buffers.camera));
    let mut tables = Vec::new();
    for i in 0..records::TABLE_NAMES.len() {
        let table = records::table(buffers, i);
        tables.push((table.width, table.rows, table.layers));
        append(table.bytes());
    }
    append(&environment_bytes(buffers).2);
    append(&texel_bytes(&buffers.texels));
    assert_eq!(places.len(), SCENE_BINDINGS.len(), "one part per binding");
    (blob, places, tables)
}

/// The state behind the lock.
#[derive(Debug, Default)]
pub struct Current {
    pub generation: u64,
    pub good: Option<Arc<Good>>,
    /// The report of the latest load when it failed.
    pub broken: Option<String>,
    pub warnings: String,
}

impl Current {
    /// What `/api/scene` answers.
    pub fn describe(&self, name: &str) -> Value {
        let image = self.good.as_ref().map(|g| {
            let c = &g.camera;
            let buffers: Vec<Value> = SCENE_BINDINGS
                .iter()
                .zip(&g.parts)
                .map(|(b, (offset, size))| {
                    let mut part = json!({
                        "name": b.name, "binding": b.binding, "offset": offset, "size": size,
                    });
                    if b.kind == BindingKind::Texture2d {
                        let (width, height) = if b.name == "texels" {
                            g.texels
                        } else {
                            g.environment
                        };
                        part["width"] = json!(width);
                        part["height"] = json!(height);
                    }
                    let table = records::TABLE_NAMES.iter().position(|n| *n == b.name);
                    if let Some(table) = table {
                        let (width, rows, layers) = g.tables[table];
                        part["width"] = json!(width);
                        part["height"] = json!(rows);
                        part["layers"] = json!(layers);
                    }
                    part
                })
                .collect();
            json!({
                "generation": g.generation,
                "width": g.header.width,
                "height": g.header.height,
                "samples": g.header.samples,
                "maxDepth": g.header.max_depth,
                "camera": {
                    "lookFrom": c.look_from.to_array(),
                    "lookAt": c.look_at.to_array(),
                    "up": c.up.to_array(),
                    "fieldOfView": c.vfov_degrees,
                },
                "buffers": buffers,
                "kernel": super::describe::kernel(&g.variant),
            })
        });
        json!({
            "name": name,
            "generation": self.generation,
            "ok": self.broken.is_none(),
            "diagnostic": self.broken,
            "warnings": self.warnings,
            "image": image,
        })
    }
}

/// The shared state and its change signal.
#[derive(Debug, Default)]
pub struct Live {
    current: Mutex<Current>,
    changed: Condvar,
}

impl Live {
    /// The state after `loaded`, which becomes the next generation.
    pub fn publish(&self, loaded: &Loaded) {
        let mut current = self.lock();
        current.generation += 1;
        match &loaded.outcome {
            Ok(ready) => {
                current.good = Some(Arc::new(Good::new(current.generation, ready)));
                current.broken = None;
                current.warnings = ready.warnings.clone();
            }
            Err(broken) => current.broken = Some(broken.report.clone()),
        }
        drop(current);
        self.changed.notify_all();
    }

    pub fn lock(&self) -> std::sync::MutexGuard<'_, Current> {
        self.current.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Waits at most `timeout` for a generation after `seen`; the generation then.
    pub fn wait_after(&self, seen: u64, timeout: Duration) -> u64 {
        let current = self.lock();
        let (current, _) = self
            .changed
            .wait_timeout_while(current, timeout, |c| c.generation <= seen)
            .unwrap_or_else(|p| p.into_inner());
        current.generation
    }
}
