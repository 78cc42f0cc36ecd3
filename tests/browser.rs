//! The page of `raytracer serve` rendering in a real browser: headless Chromium with WebGPU on
//! SwiftShader (its software adapter) runs the project's kernel over the served buffers and
//! posts its accumulated records back (a WebGPU canvas reads as black in a headless browser;
//! buffers do not). They match the CPU render of the same seed and samples within the tolerance
//! of the native CPU-vs-GPU diff; a save of the scene file brings a new image, a broken save
//! the diagnostic with the old image kept, and fixing it a new image again. Without Chromium
//! the test fails, saying how to install it (`tools/test` does).

#[path = "support/live.rs"]
mod live;
#[path = "support/twins.rs"]
mod twins;

use live::{binary, cpu_film, edit, numbered, wait_for, Running};
use raytracer::film::Film;
use raytracer::gpu::frame::AccumulationRecord;
use raytracer::live::Overrides;
use raytracer::render::Region;
use std::io::{BufRead, BufReader};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// The image size and samples of the test: small, as SwiftShader runs the kernel on the CPU.
const WIDTH: u32 = 32;
const SPP: u32 = 4;
/// Compiling the megakernel in SwiftShader takes most of this, on a loaded 2-core machine.
const FIRST_IMAGE: Duration = Duration::from_secs(240);
const NEXT_IMAGE: Duration = Duration::from_secs(90);
/// SwiftShader's compiler rounds as a GPU's may, not as the CPU does, so it misses lavapipe's
/// tolerance (`twins::SOFTWARE_TOLERANCE`); measured on the example at 32×18, 4 samples, and
/// its edit: the largest difference of a channel 7.4e-5 (relative, at least 1 absolute), the
/// mean absolute difference 7.2e-7. Held to about four times those: a path sent another way
/// changes its pixel by a whole sample's worth (about 0.25 here), far beyond either.
const SWIFTSHADER_PIXEL: f64 = 3e-4;
const SWIFTSHADER_MEAN: f64 = 3e-6;
/// The example with its grid-textured wall under the sky map (the last step): the image texture's
/// bilinear filter and the map's lookups together, measured 5.7e-4 (a channel, relative) and
/// 4.7e-6 (mean); held to about four times those, as above. The sky over solid walls measured
/// 2.3e-4, the textured wall alone 1.6e-4.
const SWIFTSHADER_SKY_PIXEL: f64 = 2e-3;
const SWIFTSHADER_SKY_MEAN: f64 = 2e-5;

/// The flags with which headless Chromium gives a page WebGPU on SwiftShader.
fn chromium(url: &str, profile: &Path) -> Command {
    let mut command = Command::new("chromium");
    command
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu-sandbox",
            "--enable-unsafe-webgpu",
            "--enable-unsafe-swiftshader",
            "--use-webgpu-adapter=swiftshader",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(url)
        .stdout(Stdio::null())
        // Its own process group, so that its helper processes end with it.
        .process_group(0);
    command
}

/// A browser whose whole process group is killed on drop.
struct Browser(Running);

impl Drop for Browser {
    fn drop(&mut self) {
        let group = format!("-{}", self.0.child.id());
        let _ = Command::new("kill").args(["-KILL", "--", &group]).status();
    }
}

fn start_browser(url: &str, profile: &Path) -> Browser {
    let found = Command::new("chromium").arg("--version").output();
    if !found.is_ok_and(|o| o.status.success()) {
        panic!("no `chromium` to run the page in: install it (`apt-get install chromium`, as tools/test does)");
    }
    Browser(Running::start(chromium(url, profile)))
}

/// A report the page posted: its fields and its body.
struct Report {
    fields: serde_json::Value,
    body: Vec<u8>,
}

impl Report {
    fn field(&self, name: &str) -> &str {
        self.fields[name].as_str().unwrap_or("")
    }
}

/// The reports in `dir` from the `seen`-th on.
fn reports(dir: &Path, seen: usize) -> Vec<Report> {
    numbered(dir)
        .into_iter()
        .skip(seen)
        .map(|(base, fields)| Report {
            fields,
            body: std::fs::read(base.with_extension("bin")).unwrap(),
        })
        .collect()
}

/// Waits for the first report after the `seen`-th that `wanted` accepts; a report of an error
/// fails the test with the page's message. Returns it and the count of reports read.
fn next_report(
    server: &mut Running,
    dir: &Path,
    seen: usize,
    timeout: Duration,
    wanted: impl Fn(&Report) -> bool,
) -> (Report, usize) {
    let mut read = seen;
    wait_for(server, "the page's report", timeout, || {
        for report in reports(dir, read) {
            read += 1;
            if report.field("status") == "error" {
                panic!("the page failed: {}", String::from_utf8_lossy(&report.body));
            }
            if wanted(&report) {
                return Some((report, read));
            }
        }
        None
    })
}

/// The film of an image report: the page's accumulation records, as the native readback reads
/// them.
fn film_of(report: &Report) -> Film {
    let width: u32 = report.field("width").parse().unwrap();
    let height: u32 = report.field("height").parse().unwrap();
    let records: &[AccumulationRecord] = bytemuck::cast_slice(&report.body);
    assert_eq!(records.len(), (width * height) as usize);
    let mut film = Film::new(Region::full(width, height));
    for (i, record) in records.iter().enumerate() {
        film.add(i, record.sums(), record.samples);
    }
    film
}

fn image_of_generation(generation: u64) -> impl Fn(&Report) -> bool {
    move |r| {
        r.field("kind") == "image"
            && r.field("status") == "done"
            && r.field("generation") == generation.to_string()
    }
}

/// Starts the server on a copy of the example scene, keeping reports; the server, its port,
/// the scene's path and the reports' directory.
fn start_server(dir: &Path) -> (Running, u16, PathBuf, PathBuf) {
    let scene = dir.join("example.cfg");
    std::fs::copy("scenes/example.cfg", &scene).unwrap();
    std::fs::copy("scenes/textures/grid.png", dir.join("grid.png")).unwrap();
    let reports = dir.join("reports");
    std::fs::create_dir(&reports).unwrap();
    let mut command = binary();
    command
        .args(["serve", scene.to_str().unwrap(), "--port", "0"])
        .args(["--width", &WIDTH.to_string(), "--spp", &SPP.to_string()])
        .arg("--report-dir")
        .arg(&reports)
        .stdout(Stdio::piped());
    let mut server = Running::start(command);
    let mut line = String::new();
    BufReader::new(server.child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let port = line
        .split("http://127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no address in {line:?}: {}", server.stderr()));
    (server, port, scene, reports)
}

fn overrides() -> Overrides {
    Overrides {
        width: Some(WIDTH),
        spp: Some(SPP),
        ..Default::default()
    }
}

#[test]
fn the_page_renders_the_cpu_image_in_chromium_and_follows_every_save() {
    let dir = tempfile::tempdir().unwrap();
    let (mut server, port, scene, dir_reports) = start_server(dir.path());
    let url = format!("http://127.0.0.1:{port}/?report");
    let browser = start_browser(&url, &dir.path().join("profile"));

    // The first image: the browser's kernel against the CPU.
    let (first, seen) = next_report(
        &mut server,
        &dir_reports,
        0,
        FIRST_IMAGE,
        image_of_generation(1),
    );
    assert_eq!(first.field("samples"), SPP.to_string());
    // The page binds the record tables as storage textures where the adapter has six of them a
    // stage and the browser's WGSL read-only storage textures, else sampled (both forms render
    // the same film, tests/gpu.rs).
    let storage_textures: u32 = first.field("storageTextures").parse().unwrap();
    let read_only: bool = first.field("readOnlyStorage").parse().unwrap();
    let expected = if storage_textures >= 6 && read_only {
        "storage"
    } else {
        "sampled"
    };
    assert_eq!(
        first.field("tables"),
        expected,
        "{storage_textures} storage textures, read-only storage in WGSL: {read_only}"
    );
    eprintln!(
        "Chromium: {storage_textures} storage textures a stage, read-only storage textures in \
         WGSL: {read_only}; tables {expected}"
    );
    // Whichever form it binds, Chromium's compiler takes the served one (the storage form).
    assert!(read_only, "Chromium's WGSL has read-only storage textures");
    assert_eq!(first.field("storageForm"), "compiles");
    let page = film_of(&first);
    let cpu = cpu_film(&scene, &overrides());
    twins::agree_within(
        "example in Chromium",
        &cpu,
        &page,
        "WebGPU on SwiftShader in Chromium",
        SWIFTSHADER_PIXEL,
        SWIFTSHADER_MEAN,
    )
    .unwrap_or_else(|message| panic!("{message}"));

    // A save that changes the scene, a wall's colour made an image texture (the texture atlas
    // reaches the page): a new image, the CPU's of the new file.
    edit(
        &scene,
        "name = \"solidColor\";\ncolor = {\nr = 0.65;\ng = 0.05;\nb = 0.05;\n};",
        "name = \"image\"; file = \"grid.png\";\nfactor = {\nr = 0.9;\ng = 0.9;\nb = 0.9;\n};",
    );
    let (second, seen) = next_report(
        &mut server,
        &dir_reports,
        seen,
        NEXT_IMAGE,
        image_of_generation(2),
    );
    let edited = cpu_film(&scene, &overrides());
    twins::agree_within(
        "example edited, in Chromium",
        &edited,
        &film_of(&second),
        "the page after the save",
        SWIFTSHADER_PIXEL,
        SWIFTSHADER_MEAN,
    )
    .unwrap_or_else(|message| panic!("{message}"));
    assert_ne!(first.body, second.body, "the save changed the image");

    // A broken save: the diagnostic `check` prints, shown on the page; the image kept.
    edit(&scene, "samples = 100;", "samples = 100 oops;");
    let (broken, seen) = next_report(&mut server, &dir_reports, seen, NEXT_IMAGE, |r| {
        r.field("status") == "broken"
    });
    let check = binary().arg("check").arg(&scene).output().unwrap();
    assert_eq!(check.status.code(), Some(1));
    let diagnostic = String::from_utf8_lossy(&broken.body);
    assert_eq!(
        diagnostic,
        String::from_utf8_lossy(&check.stderr),
        "the page shows check's text"
    );
    assert!(diagnostic.contains("example.cfg:"), "{diagnostic}");
    let (kept, seen) = next_report(&mut server, &dir_reports, seen, NEXT_IMAGE, |r| {
        r.field("status") == "kept"
    });
    assert_eq!(kept.body, second.body, "the last good image stays");

    // Fixed again: rendering resumes with the scene as it now is.
    edit(&scene, "samples = 100 oops;", "samples = 100;");
    let (fixed, seen) = next_report(
        &mut server,
        &dir_reports,
        seen,
        NEXT_IMAGE,
        image_of_generation(4),
    );
    assert_eq!(
        fixed.body, second.body,
        "the same scene renders the same image"
    );

    // An environment light: its map and tables reach the page as the texture `upload` makes
    // (binding 8), and the page's image is the CPU's.
    std::fs::copy("scenes/sky.hdr", dir.path().join("sky.hdr")).unwrap();
    edit(
        &scene,
        "ambient = 0.0;",
        "ambient = 0.0; environment = { file = \"sky.hdr\"; rotate = 30.0; };",
    );
    let (lit, _) = next_report(
        &mut server,
        &dir_reports,
        seen,
        NEXT_IMAGE,
        image_of_generation(5),
    );
    twins::agree_within(
        "example under the sky, in Chromium",
        &cpu_film(&scene, &overrides()),
        &film_of(&lit),
        "the page with an environment map",
        SWIFTSHADER_SKY_PIXEL,
        SWIFTSHADER_SKY_MEAN,
    )
    .unwrap_or_else(|message| panic!("{message}"));
    assert_ne!(lit.body, fixed.body, "the sky lights the scene");
    drop(browser);
}
