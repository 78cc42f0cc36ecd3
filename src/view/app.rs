//! The window and its events: the first load, the device shared by the surface and the
//! renderer, the render thread, bands added to the displayed film as they come, the camera
//! moved by the mouse and keys, resizing, saving, reloads and their diagnostics.

use super::display::{Captured, Display};
use super::keys;
use super::overlay::draw_panel;
use super::worker::{self, Band, Job, Shared};
use super::{camera, save, Options, ViewError};
use crate::denoise::{Denoiser, Input};
use crate::film::features::FeatureFilm;
use crate::film::tonemap::to_srgb8;
use crate::film::Film;
use crate::gpu::{adapter, device, pipeline, Budget, Gpu};
use crate::layout::{self, SceneBuffers};
use crate::live::{self, Loaded, Ready};
use crate::render::{CpuRenderer, GpuRenderer, Region, Renderer};
use crate::scene::{Camera, MAX_RESOLUTION};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop, EventLoopProxy};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::{Window, WindowId};

/// What other threads tell the window.
pub enum Event {
    Band(Band),
    Loaded(Box<Loaded>, Instant),
    Failed(String),
}

/// The window, its device and display, and the render thread's handle.
struct Open {
    window: Arc<Window>,
    gpu: Gpu,
    display: Display,
    shared: Arc<Shared>,
    backend: String,
}

/// The image being accumulated and shown.
struct Image {
    film: Film,
    features: Option<FeatureFilm>,
    /// What the window shows: 8-bit sRGB RGBA.
    rgba: Vec<u8>,
    /// The denoised mean radiance, when shown instead.
    denoised: Option<Vec<[f32; 3]>>,
    spp: u32,
    started: Instant,
    paths: u64,
}

impl Image {
    fn new(width: u32, height: u32, features: bool) -> Image {
        let region = Region::full(width, height);
        Image {
            film: Film::new(region),
            features: features.then(|| FeatureFilm::new(region)),
            rgba: vec![0; 4 * region.pixels() as usize],
            denoised: None,
            spp: 0,
            started: Instant::now(),
            paths: 0,
        }
    }
}

struct App {
    options: Options,
    proxy: EventLoopProxy<Event>,
    instance: wgpu::Instance,
    open: Option<Open>,
    /// The last scene that loaded, and the files the latest load read.
    ready: Option<Ready>,
    files: Vec<PathBuf>,
    /// The report of the latest load when it failed.
    broken: Option<String>,
    /// Good loads so far.
    generation: u64,
    home: Option<Camera>,
    camera: Option<Camera>,
    epoch: u64,
    image: Image,
    paused: bool,
    /// When the change that caused the latest reload happened, until its first frame shows.
    reloading: Option<Instant>,
    /// A frame to write to the snapshot directory at the next redraw, with its state.
    snapshot_due: Option<&'static str>,
    snapshots: u32,
    denoiser: Option<Result<Denoiser, String>>,
    show_denoised: bool,
    mouse: (PhysicalPosition<f64>, bool, bool),
    modifiers: ModifiersState,
    title_at: Instant,
}

/// Gathers the feature buffers when a denoiser can be built.
const FEATURES: bool = cfg!(feature = "denoise");

pub fn run(options: Options) -> Result<(), ViewError> {
    let err = |e: &dyn std::fmt::Display| ViewError(e.to_string());
    let event_loop = EventLoop::<Event>::with_user_event()
        .build()
        .map_err(|e| ViewError(format!("cannot open a window: {e}")))?;
    let first = live::load(&options.scene, &options.overrides);
    let proxy = event_loop.create_proxy();
    let reload_proxy = proxy.clone();
    live::spawn_reloader(
        options.scene.clone(),
        options.overrides,
        &first,
        move |l, at| {
            let _ = reload_proxy.send_event(Event::Loaded(Box::new(l), at));
        },
    )
    .map_err(|e| err(&e))?;
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
        Box::new(event_loop.owned_display_handle()),
    ));
    let mut app = App {
        options,
        proxy,
        instance,
        open: None,
        ready: None,
        files: Vec::new(),
        broken: None,
        generation: 0,
        home: None,
        camera: None,
        epoch: 0,
        image: Image::new(1, 1, false),
        paused: false,
        reloading: None,
        snapshot_due: None,
        snapshots: 0,
        denoiser: None,
        show_denoised: true,
        mouse: (PhysicalPosition::new(0.0, 0.0), false, false),
        modifiers: ModifiersState::empty(),
        title_at: Instant::now(),
    };
    app.take_load(first, None);
    event_loop.run_app(&mut app).map_err(|e| err(&e))
}

impl App {
    /// The image size: the camera's (which follows the window), else a default.
    fn size(&self) -> (u32, u32) {
        self.camera
            .as_ref()
            .map_or((640, 360), |c| (c.width, c.height))
    }

    fn target(&self) -> u32 {
        self.ready
            .as_ref()
            .map_or(1, |r| r.buffers.header.samples.max(1))
    }

    /// A new load: a good one becomes the scene (keeping the user's camera unless the file's
    /// changed), a broken one shows its report over the last image.
    fn take_load(&mut self, loaded: Loaded, changed: Option<Instant>) {
        self.files = loaded.files;
        match loaded.outcome {
            Err(broken) => {
                eprint!("{}", broken.report);
                self.broken = Some(broken.report);
                self.snapshot_due = Some("broken");
                if let Some(open) = &self.open {
                    open.window.request_redraw();
                }
            }
            Ok(ready) => {
                eprint!("{}", ready.warnings);
                self.broken = None;
                self.generation += 1;
                let home = ready.scene.camera.clone();
                let same_home = self.home.as_ref() == Some(&home);
                if !same_home {
                    if let (Some(open), Some(old)) = (&self.open, &self.home) {
                        if (old.width, old.height) != (home.width, home.height) {
                            let _ = open
                                .window
                                .request_inner_size(PhysicalSize::new(home.width, home.height));
                        }
                    }
                    self.camera = Some(home.clone());
                }
                self.home = Some(home);
                let buffers = Arc::new(ready.buffers.clone());
                self.ready = Some(ready);
                self.reloading = changed;
                self.restart(Some(buffers));
            }
        }
    }

    /// Starts a new accumulation (of a new scene when given): a new epoch for the thread.
    fn restart(&mut self, scene: Option<Arc<SceneBuffers>>) {
        let (Some(ready), Some(camera)) = (&self.ready, &self.camera) else {
            return;
        };
        let Ok(record) = layout::camera::camera_record(camera) else {
            return;
        };
        let header = layout::SceneHeader {
            width: camera.width,
            height: camera.height,
            ..ready.buffers.header
        };
        self.epoch += 1;
        let (epoch, paused, target) = (self.epoch, self.paused, self.target());
        let keep =
            (self.image.film.width(), self.image.film.height()) == (header.width, header.height);
        let mut image = Image::new(header.width, header.height, FEATURES);
        if keep {
            // The old pixels stay until the new bands cover them.
            image.rgba = std::mem::take(&mut self.image.rgba);
        }
        self.image = image;
        if let Some(open) = &self.open {
            open.shared.update(|job| {
                job.epoch = epoch;
                if scene.is_some() {
                    job.scene = scene;
                }
                job.header = header;
                job.camera = record;
                job.target = target;
                job.paused = paused;
            });
        }
    }

    /// Moves the camera with `change` and restarts.
    fn change_camera(&mut self, change: impl FnOnce(&mut Camera)) {
        let Some(camera) = &mut self.camera else {
            return;
        };
        let before = camera.clone();
        change(camera);
        if camera.basis().is_err() {
            *camera = before;
            return;
        }
        self.restart(None);
    }

    /// Opens the window, the device, the display and the render thread.
    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<(), String> {
        let (width, height) = self.size();
        let attributes = Window::default_attributes()
            .with_title(self.name())
            .with_inner_size(PhysicalSize::new(width, height));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| e.to_string())?,
        );
        let surface = self
            .instance
            .create_surface(window.clone())
            .map_err(|e| e.to_string())?;
        let adapter = self.choose_adapter(&surface)?;
        let gpu = pollster::block_on(device::open(&adapter)).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        let display = Display::new(
            &gpu,
            &adapter,
            surface,
            (w, h),
            self.options.snapshots.is_some(),
        )?;
        let use_gpu = self
            .options
            .gpu
            .unwrap_or_else(|| self.options.adapter.is_some() || adapter::auto_uses_gpu(&gpu.info));
        let backend = if use_gpu {
            format!("GPU ({})", gpu.info.name)
        } else {
            format!("CPU (shown through {})", gpu.info.name)
        };
        eprintln!("view: rendering on the {backend}");
        let shared = Shared::new(Job {
            epoch: 0,
            scene: None,
            header: Default::default(),
            camera: Default::default(),
            target: 0,
            paused: false,
            features: FEATURES,
            quit: false,
        });
        self.spawn_worker(&shared, &gpu, use_gpu)?;
        self.open = Some(Open {
            window,
            gpu,
            display,
            shared,
            backend,
        });
        if (w, h) != (width, height) {
            self.resize(w, h);
        }
        let scene = self.ready.as_ref().map(|r| Arc::new(r.buffers.clone()));
        self.restart(scene);
        Ok(())
    }

    /// The adapter that can present to `surface`: `--adapter`'s, else the best.
    fn choose_adapter(&self, surface: &wgpu::Surface<'_>) -> Result<wgpu::Adapter, String> {
        let mut adapters: Vec<wgpu::Adapter> =
            pollster::block_on(adapter::adapters(&self.instance))
                .into_iter()
                .filter(|a| a.is_surface_supported(surface))
                .collect();
        let infos: Vec<_> = adapters.iter().map(wgpu::Adapter::get_info).collect();
        let name = adapter::requested_name(self.options.adapter.as_deref());
        match adapter::choose_index(&infos, name.as_deref()) {
            Some(i) => Ok(adapters.swap_remove(i)),
            None => Err(crate::gpu::no_adapter_message(
                name.as_deref(),
                &infos.iter().map(adapter::describe).collect::<Vec<_>>(),
            )),
        }
    }

    /// Starts the render thread on the GPU (the device shared with the window) or the CPU.
    fn spawn_worker(&self, shared: &Arc<Shared>, gpu: &Gpu, use_gpu: bool) -> Result<(), String> {
        let (shared, gpu) = (shared.clone(), gpu.clone());
        let threads = self.options.threads;
        let (bands, failures) = (self.proxy.clone(), self.proxy.clone());
        // One pipeline per scene variant: a reload with the same features reuses its kernel.
        let kernels = pipeline::Kernels::new();
        let open = move |buffers: &SceneBuffers| -> Result<Renderer, String> {
            if !use_gpu {
                return CpuRenderer::new(buffers.clone(), threads)
                    .map(Renderer::Cpu)
                    .map_err(|e| e.to_string());
            }
            let budget = Budget::for_adapter(&gpu.info);
            let renderer = pollster::block_on(GpuRenderer::new(&gpu, &kernels, buffers, budget))
                .map_err(|e| e.to_string())?;
            Ok(Renderer::Gpu(Box::new(renderer)))
        };
        std::thread::Builder::new()
            .name("view-render".into())
            .spawn(move || {
                worker::run(
                    &shared,
                    open,
                    |band| bands.send_event(Event::Band(band)).is_ok(),
                    |err| {
                        let _ = failures.send_event(Event::Failed(err));
                    },
                )
            })
            .map_err(|e| e.to_string())?;
        Ok(())
    }

    fn name(&self) -> String {
        self.options
            .scene
            .file_name()
            .map_or("scene".into(), |n| n.to_string_lossy().into_owned())
    }

    /// Follows a new window size: the image is rendered at it.
    fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 || (width, height) == self.size() {
            return;
        }
        if let Some(open) = &mut self.open {
            open.display.resize(&open.gpu, width, height);
        }
        if let Some(camera) = &mut self.camera {
            camera.resize(Some(width), Some(height), MAX_RESOLUTION);
        }
        self.restart(None);
    }

    /// Adds a band to the image and shows it.
    fn add_band(&mut self, band: Band) {
        if band.epoch != self.epoch {
            return;
        }
        let image = &mut self.image;
        let region = band.rendered.film.region();
        if image.film.merge(&band.rendered.film).is_err() {
            return;
        }
        if let (Some(features), Some(part)) = (&mut image.features, &band.rendered.features) {
            let _ = features.merge(part);
        }
        image.paths += region.pixels() * u64::from(band.rendered.samples());
        image.spp = band.complete;
        let width = image.film.width();
        for y in region.y..region.y + region.height {
            for x in 0..width {
                let i = image.film.index(x, y);
                let mean = image.film.pixel_mean(i).map(to_srgb8);
                image.rgba[4 * i..4 * i + 4].copy_from_slice(&[mean[0], mean[1], mean[2], 255]);
            }
        }
        if image.spp >= self.target() {
            self.denoise();
            self.snapshot_due = Some("done");
        }
        if let Some(open) = &self.open {
            open.window.request_redraw();
        }
    }

    /// Denoises the finished image when a denoiser is built in (once per image).
    fn denoise(&mut self) {
        let Some(features) = &self.image.features else {
            return;
        };
        let denoiser = self
            .denoiser
            .get_or_insert_with(|| Denoiser::new().map_err(|e| e.to_string()));
        let Ok(denoiser) = denoiser else {
            return;
        };
        let film = &self.image.film;
        let means = features.means(film.counts());
        let color = film.mean();
        match denoiser.denoise(&Input::new(&color, &means)) {
            Ok(out) => self.image.denoised = Some(out),
            Err(e) => eprintln!("view: cannot denoise: {e}"),
        }
    }

    /// The pixels to show: the image (or its denoised form), and the diagnostic over it.
    fn frame(&self) -> Vec<u8> {
        let mut rgba = match (&self.image.denoised, self.show_denoised) {
            (Some(denoised), true) => denoised
                .iter()
                .flat_map(|p| [to_srgb8(p[0]), to_srgb8(p[1]), to_srgb8(p[2]), 255])
                .collect(),
            _ => self.image.rgba.clone(),
        };
        if let Some(report) = &self.broken {
            let (w, h) = (self.image.film.width(), self.image.film.height());
            draw_panel(&mut rgba, w, h, report);
        }
        rgba
    }

    fn redraw(&mut self) {
        let frame = self.frame();
        let due = self.snapshot_due.take();
        let Some(open) = &mut self.open else {
            return;
        };
        if frame.len() != 4 * (open.display_size().0 * open.display_size().1) as usize {
            return;
        }
        let capture = due.is_some() && self.options.snapshots.is_some();
        match open.display.show(&open.gpu, &frame, capture) {
            Ok(captured) => {
                if let (Some(state), Some(captured)) = (due, captured) {
                    self.write_snapshot(state, &captured);
                }
            }
            Err(err) => {
                self.snapshot_due = due;
                eprintln!("view: {err}");
                return;
            }
        }
        if let Some(changed) = self.reloading.filter(|_| self.image.paths > 0) {
            eprintln!(
                "view: reloaded; first frame {:.1} ms after the change",
                changed.elapsed().as_secs_f64() * 1e3
            );
            self.reloading = None;
        }
        self.update_title(false);
    }

    fn update_title(&mut self, now: bool) {
        if !now
            && self.title_at.elapsed() < Duration::from_millis(200)
            && self.image.spp < self.target()
        {
            return;
        }
        self.title_at = Instant::now();
        let Some(open) = &self.open else { return };
        let secs = self.image.started.elapsed().as_secs_f64().max(1e-3);
        let rate = self.image.paths as f64 / secs;
        let state = if self.broken.is_some() {
            ", scene broken (see stderr)"
        } else if self.paused {
            ", paused"
        } else if self.image.spp >= self.target() {
            if self.image.denoised.is_some() && self.show_denoised {
                ", done, denoised"
            } else {
                ", done"
            }
        } else {
            ""
        };
        open.window.set_title(&format!(
            "{}: {}/{} spp, {:.3} M samples/s, {}{state}",
            self.name(),
            self.image.spp,
            self.target(),
            rate / 1e6,
            open.backend
        ));
    }

    fn write_snapshot(&mut self, state: &str, frame: &Captured) {
        let Some(dir) = &self.options.snapshots else {
            return;
        };
        let n = self.snapshots;
        self.snapshots += 1;
        let png = dir.join(format!("{n:04}.png"));
        let saved = image::save_buffer(
            &png,
            &frame.rgb,
            frame.width,
            frame.height,
            image::ColorType::Rgb8,
        );
        let meta = serde_json::json!({
            "state": state,
            "generation": self.generation,
            "spp": self.image.spp,
            "width": frame.width,
            "height": frame.height,
        });
        let temp = dir.join(format!(".{n:04}.json.tmp"));
        let written = saved.map_err(|e| e.to_string()).and_then(|()| {
            std::fs::write(&temp, meta.to_string())
                .and_then(|()| std::fs::rename(&temp, dir.join(format!("{n:04}.json"))))
                .map_err(|e| e.to_string())
        });
        if let Err(err) = written {
            eprintln!("view: cannot write the snapshot {}: {err}", png.display());
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, code: KeyCode) {
        let fast = self.modifiers.shift_key();
        match code {
            KeyCode::Escape => self.quit(event_loop),
            KeyCode::KeyW => self.change_camera(|c| camera::fly(c, 1.0, 0.0, 0.0, fast)),
            KeyCode::KeyS => self.change_camera(|c| camera::fly(c, -1.0, 0.0, 0.0, fast)),
            KeyCode::KeyA => self.change_camera(|c| camera::fly(c, 0.0, -1.0, 0.0, fast)),
            KeyCode::KeyD => self.change_camera(|c| camera::fly(c, 0.0, 1.0, 0.0, fast)),
            KeyCode::KeyQ => self.change_camera(|c| camera::fly(c, 0.0, 0.0, -1.0, fast)),
            KeyCode::KeyE => self.change_camera(|c| camera::fly(c, 0.0, 0.0, 1.0, fast)),
            KeyCode::BracketLeft => self.change_camera(|c| camera::zoom(c, 1.0 / 1.1)),
            KeyCode::BracketRight => self.change_camera(|c| camera::zoom(c, 1.1)),
            KeyCode::KeyR => {
                let (Some(home), (w, h)) = (self.home.clone(), self.size()) else {
                    return;
                };
                self.change_camera(|c| {
                    *c = home;
                    c.resize(Some(w), Some(h), MAX_RESOLUTION);
                });
            }
            KeyCode::Space => {
                self.paused = !self.paused;
                let paused = self.paused;
                if let Some(open) = &self.open {
                    open.shared.update(|job| job.paused = paused);
                }
                self.update_title(true);
            }
            KeyCode::KeyP => self.save_image(),
            KeyCode::KeyC => self.save_camera(),
            KeyCode::KeyN => {
                if !FEATURES {
                    let err = crate::denoise::DenoiseError::NotBuilt;
                    eprintln!("view: no denoiser: {err}");
                } else if self.image.denoised.is_none() {
                    self.denoise();
                    if let Some(Err(err)) = &self.denoiser {
                        eprintln!("view: no denoiser: {err}");
                    }
                } else {
                    self.show_denoised = !self.show_denoised;
                }
                self.redraw_soon();
            }
            KeyCode::KeyH | KeyCode::F1 => println!("{}", keys::HELP),
            _ => {}
        }
    }

    fn redraw_soon(&self) {
        if let Some(open) = &self.open {
            open.window.request_redraw();
        }
    }

    fn save_image(&self) {
        let denoised = self
            .image
            .denoised
            .as_deref()
            .filter(|_| self.show_denoised);
        match save::save_image(&self.options.base, &self.files, &self.image.film, denoised) {
            Ok(paths) => {
                let names: Vec<_> = paths.iter().map(|p| p.display().to_string()).collect();
                println!("saved {} ({} spp)", names.join(" and "), self.image.spp);
            }
            Err(err) => eprintln!("view: {err}"),
        }
    }

    fn save_camera(&self) {
        let Some(camera) = &self.camera else { return };
        match save::save_camera(&self.options.base, &self.files, camera) {
            Ok((path, text)) => println!("wrote {}:\n{text}", path.display()),
            Err(err) => eprintln!("view: {err}"),
        }
    }

    fn quit(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(open) = &self.open {
            open.shared.update(|job| job.quit = true);
        }
        event_loop.exit();
    }

    fn mouse_moved(&mut self, position: PhysicalPosition<f64>) {
        let (last, left, right) = self.mouse;
        self.mouse.0 = position;
        let (dx, dy) = ((position.x - last.x) as f32, (position.y - last.y) as f32);
        if right || (left && self.modifiers.shift_key()) {
            self.change_camera(|c| camera::look(c, dx, dy));
        } else if left {
            self.change_camera(|c| camera::orbit(c, dx, dy));
        }
    }
}

impl Open {
    fn display_size(&self) -> (u32, u32) {
        let size = self.window.inner_size();
        (size.width, size.height)
    }
}

impl ApplicationHandler<Event> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.open.is_some() {
            return;
        }
        if let Err(err) = self.open_window(event_loop) {
            eprintln!("error: view: {err}");
            event_loop.exit();
        }
    }

    fn user_event(&mut self, _: &ActiveEventLoop, event: Event) {
        match event {
            Event::Band(band) => self.add_band(band),
            Event::Loaded(loaded, at) => self.take_load(*loaded, Some(at)),
            Event::Failed(err) => {
                eprintln!("view: {err}");
                self.broken = Some(format!("error: {err}\n"));
                self.redraw_soon();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => self.quit(event_loop),
            WindowEvent::Resized(size) => self.resize(size.width, size.height),
            WindowEvent::RedrawRequested => self.redraw(),
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } => {
                if let (ElementState::Pressed, PhysicalKey::Code(code)) =
                    (event.state, event.physical_key)
                {
                    self.key(event_loop, code);
                }
            }
            WindowEvent::CursorMoved { position, .. } => self.mouse_moved(position),
            WindowEvent::MouseInput { state, button, .. } => {
                let down = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => self.mouse.1 = down,
                    MouseButton::Right => self.mouse.2 = down,
                    _ => {}
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => (p.y / 40.0) as f32,
                };
                self.change_camera(|c| camera::dolly(c, steps));
            }
            _ => {}
        }
    }
}
