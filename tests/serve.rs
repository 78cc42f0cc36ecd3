//! `raytracer serve` as a client sees it: over raw TCP, it serves its page, its script, the
//! current scene's kernel and buffers and nothing else (no path from a request names a file), answers only
//! requests that name it by its loopback address and port, refuses malformed and oversized
//! requests with their status and keeps serving, and binds beyond loopback only when told, with
//! a warning. The browser's side (the page rendering in headless Chromium) is `tests/browser.rs`.

#[path = "support/live.rs"]
mod live;

use live::{binary, wait_for, Running};
use raytracer::gpu::records::TableAccess;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::PathBuf;
use std::process::Stdio;
use std::time::Duration;

/// A running server on a copy of the example scene.
struct Served {
    running: Running,
    port: u16,
    scene: PathBuf,
    _dir: tempfile::TempDir,
}

/// Starts `raytracer serve` on a free port with `extra` arguments.
fn serve(extra: &[&str]) -> Served {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("example.cfg");
    std::fs::copy("scenes/example.cfg", &scene).unwrap();
    let mut command = binary();
    command
        .args([
            "serve",
            scene.to_str().unwrap(),
            "--port",
            "0",
            "--width",
            "16",
        ])
        .args(extra)
        .stdout(Stdio::piped());
    let mut running = Running::start(command);
    let mut line = String::new();
    let stdout = running.child.stdout.take().unwrap();
    BufReader::new(stdout).read_line(&mut line).unwrap();
    // "serving FILE at http://ADDRESS:PORT/ (Ctrl-C stops)"
    let port = line
        .rsplit_once("http://")
        .and_then(|(_, rest)| rest.split_once('/'))
        .and_then(|(address, _)| address.rsplit_once(':'))
        .and_then(|(_, port)| port.parse().ok())
        .unwrap_or_else(|| panic!("no address in {line:?}; stderr:\n{}", running.stderr()));
    Served {
        running,
        port,
        scene,
        _dir: dir,
    }
}

/// A response as read off the wire.
#[derive(Debug)]
struct Answer {
    status: u16,
    head: String,
    body: Vec<u8>,
}

impl Served {
    /// The scene as the native renderer loads it at the size served (16 wide).
    fn native(&self) -> raytracer::live::Ready {
        let overrides = raytracer::live::Overrides {
            width: Some(16),
            ..Default::default()
        };
        raytracer::live::load(&self.scene, &overrides)
            .outcome
            .unwrap()
    }
}

impl Answer {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// Sends `request` as it is to `address` and reads the whole answer.
fn exchange_at(address: SocketAddr, request: &[u8]) -> Answer {
    let mut stream = TcpStream::connect(address).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    stream.write_all(request).unwrap();
    let mut bytes = Vec::new();
    let _ = stream.read_to_end(&mut bytes);
    let end = bytes
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .unwrap_or_else(|| panic!("no response head in {:?}", String::from_utf8_lossy(&bytes)));
    let head = String::from_utf8_lossy(&bytes[..end]).into_owned();
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no status in {head:?}"));
    Answer {
        status,
        head,
        body: bytes[end + 4..].to_vec(),
    }
}

impl Served {
    fn address(&self) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], self.port))
    }

    fn host(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    fn exchange(&self, request: &[u8]) -> Answer {
        exchange_at(self.address(), request)
    }

    /// GET `target` with the server's own Host.
    fn get(&self, target: &str) -> Answer {
        let request = format!("GET {target} HTTP/1.1\r\nHost: {}\r\n\r\n", self.host());
        self.exchange(request.as_bytes())
    }

    /// The page is still served and the process still runs.
    fn assert_serving(&mut self) {
        self.running.assert_running("serve");
        let page = self.get("/");
        assert_eq!(page.status, 200, "{page:?}");
        assert_eq!(page.text(), raytracer::serve::INDEX_HTML);
    }
}

#[test]
fn it_serves_its_page_script_kernel_and_the_scene_buffers() {
    let served = serve(&[]);
    let page = served.get("/");
    assert_eq!(page.status, 200);
    assert!(
        page.head.contains("Content-Type: text/html"),
        "{}",
        page.head
    );
    assert!(
        page.head
            .contains("Content-Security-Policy: default-src 'none'"),
        "{}",
        page.head
    );
    assert_eq!(page.text(), raytracer::serve::INDEX_HTML);
    let script = served.get("/app.js");
    assert_eq!(
        (script.status, script.text()),
        (200, raytracer::serve::APP_JS.to_string())
    );
    let kernel = served.get("/kernel.wgsl");
    assert_eq!(kernel.text(), raytracer::gpu::shader::SOURCE);

    let scene: serde_json::Value = serde_json::from_slice(&served.get("/api/scene").body).unwrap();
    assert_eq!(scene["ok"], true, "{scene}");
    assert_eq!(scene["name"], "example");
    let image = &scene["image"];
    assert_eq!(
        (image["width"].as_u64(), image["height"].as_u64()),
        (Some(16), Some(9))
    );
    let generation = image["generation"].as_u64().unwrap();
    let buffers = served.get(&format!("/api/buffers?generation={generation}"));
    assert_eq!(buffers.status, 200);
    // The bytes are the native renderer's: header, camera, each record table's texels in order,
    // and the textures (here the 1x1 dummies).
    let native = served.native();
    let mut expected = bytemuck::bytes_of(&native.buffers.header).to_vec();
    expected.extend_from_slice(bytemuck::bytes_of(&native.buffers.camera));
    for table in raytracer::gpu::records::tables(&native.buffers) {
        expected.extend_from_slice(table.bytes());
    }
    expected.extend_from_slice(&raytracer::gpu::upload::environment_bytes(&native.buffers).2);
    expected.extend(raytracer::gpu::upload::texel_bytes(&native.buffers.texels));
    assert_eq!(
        buffers.body, expected,
        "the served buffers are the uploaded bytes"
    );
    let stale = served.get(&format!("/api/buffers?generation={}", generation + 1));
    assert_eq!(stale.status, 409);
}

/// The names of `module`'s functions and entry points.
fn function_names(module: &naga::Module) -> Vec<String> {
    let mut names: Vec<String> = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .chain(module.entry_points.iter().map(|e| e.name.clone()))
        .collect();
    names.sort();
    names
}

/// The record tables `module` binds as storage textures and as sampled ones.
fn table_forms(module: &naga::Module) -> (usize, usize) {
    let arrayed = |class: fn(&naga::ImageClass) -> bool| {
        module
            .global_variables
            .iter()
            .filter(|(_, g)| match &module.types[g.ty].inner {
                naga::TypeInner::Image {
                    arrayed: true,
                    class: c,
                    ..
                } => class(c),
                _ => false,
            })
            .count()
    };
    (
        arrayed(|c| matches!(c, naga::ImageClass::Storage { .. })),
        arrayed(|c| matches!(c, naga::ImageClass::Sampled { .. })),
    )
}

#[test]
fn the_page_gets_the_scenes_kernel_pruned_as_the_native_renderer_builds_it() {
    // `/api/kernel` writes the scene's kernel as WGSL: its flags set, the code they close
    // pruned, as `gpu::pipeline::create` gives the device. The text parses and validates, holds
    // no override, binds the tables as asked, and has the native module's functions, far fewer
    // than the universal kernel's; a stale generation or no access given is refused.
    use raytracer::gpu::{shader, specialise};
    use raytracer::layout::variant::Variant;
    let served = serve(&[]);
    let scene: serde_json::Value = serde_json::from_slice(&served.get("/api/scene").body).unwrap();
    let image = &scene["image"];
    let generation = image["generation"].as_u64().unwrap();
    let native = served.native();
    let variant = Variant::of(&native.buffers);
    assert_eq!(
        image["kernel"]["stack"].as_u64(),
        Some(variant.stack.into())
    );
    let universal = naga::front::wgsl::parse_str(shader::SOURCE).unwrap();
    for (tables, access, stored) in [
        ("storage", TableAccess::Storage, true),
        ("sampled", TableAccess::Sampled, false),
    ] {
        let answer = served.get(&format!(
            "/api/kernel?generation={generation}&tables={tables}"
        ));
        assert_eq!(answer.status, 200, "{}", answer.text());
        let code = answer.text();
        let module = naga::front::wgsl::parse_str(&code)
            .unwrap_or_else(|e| panic!("{tables}: {}", e.emit_to_string(&code)));
        specialise::validate(&module, &code).unwrap_or_else(|e| panic!("{tables}: {e}"));
        assert!(module.overrides.is_empty(), "{tables}: an override is left");
        let source = shader::source(variant.stack, access);
        let written = specialise::wgsl(&source, shader::ENTRY_POINT, &variant.constants());
        assert_eq!(
            code,
            written.unwrap(),
            "{tables}: the scene's stack, flags and tables"
        );
        let built = specialise::module(&source, shader::ENTRY_POINT, &variant.constants()).unwrap();
        // The tables the kernel reads (compaction drops a table no code left reads), each in
        // the form asked for.
        let (storage, sampled) = table_forms(&module);
        assert_eq!((storage, sampled), table_forms(&built), "{tables}");
        assert!(
            storage.min(sampled) == 0 && storage.max(sampled) > 0,
            "{tables}: {storage}, {sampled}"
        );
        assert_eq!(storage > 0, stored, "{tables}");
        // The same functions (naga's writer renames a few where names collide: `disc_1`).
        let names = function_names(&module);
        assert_eq!(names.len(), function_names(&built).len(), "{tables}");
        // The example has no cylinder, cone, noise, mesh or medium: none of their code.
        let universal = function_names(&universal);
        for prefix in ["cylinder_", "cone_", "perlin", "mesh_", "medium"] {
            let has = |names: &[String]| names.iter().any(|n| n.starts_with(prefix));
            assert!(has(&universal) && !has(&names), "{tables}: {prefix}");
        }
        assert!(names.len() < universal.len(), "{tables}");
    }
    let stale = served.get(&format!(
        "/api/kernel?generation={}&tables=storage",
        generation + 1
    ));
    assert_eq!(stale.status, 409);
    let unsaid = served.get(&format!("/api/kernel?generation={generation}"));
    assert_eq!(
        (unsaid.status, unsaid.text()),
        (
            400,
            "give the tables' access: storage or sampled\n".to_string()
        )
    );
}

#[test]
fn no_path_of_a_request_names_a_file() {
    let mut served = serve(&[]);
    let scene_text = std::fs::read_to_string(&served.scene).unwrap();
    let absolute = served.scene.display().to_string();
    let targets = [
        "/../Cargo.toml".to_string(),
        "/..%2fCargo.toml".into(),
        "/%2e%2e/%2e%2e/%2e%2e/etc/passwd".into(),
        "/../../../../../../etc/passwd".into(),
        "//etc/passwd".into(),
        "/etc/passwd".into(),
        "/app.js/../../Cargo.toml".into(),
        "/./app.js".into(),
        "/app.js/".into(),
        "/APP.JS".into(),
        "/index.html".into(),
        "/example.cfg".into(),
        format!("/{}", absolute.trim_start_matches('/')),
        format!("/..{absolute}"),
        "/src/serve/page/app.js".into(),
        "/api/../app.js".into(),
        "/api/buffers/../../Cargo.toml".into(),
        "/%00".into(),
        "/\\..\\Cargo.toml".into(),
    ];
    for target in &targets {
        let answer = served.get(target);
        assert!(
            answer.status == 404 || answer.status == 400,
            "{target}: {} {}",
            answer.status,
            answer.text()
        );
        let text = answer.text();
        assert!(
            !text.contains("root:") && !text.contains("[package]"),
            "{target}: {text}"
        );
        assert!(
            !text.contains(&scene_text[..40]),
            "{target} served the scene file"
        );
    }
    // A target that is not a path at all.
    for target in [
        "../Cargo.toml",
        "*",
        "http://127.0.0.1/etc/passwd",
        "Cargo.toml",
    ] {
        assert_eq!(served.get(target).status, 400, "{target}");
    }
    served.assert_serving();
}

#[test]
fn only_requests_naming_the_server_itself_are_answered() {
    let mut served = serve(&[]);
    let port = served.port;
    let with_host = |host: &str| format!("GET / HTTP/1.1\r\nHost: {host}\r\n\r\n");
    for host in [
        format!("evil.example:{port}"),
        format!("127.0.0.1.nip.io:{port}"),
        format!("localhost.evil.example:{port}"),
        format!("127.0.0.1:{}", port.wrapping_add(1)),
        "127.0.0.1".into(),
        format!("10.0.0.1:{port}"),
        format!("0.0.0.0:{port}"),
    ] {
        let answer = served.exchange(with_host(&host).as_bytes());
        assert_eq!(answer.status, 403, "Host {host}: {}", answer.text());
        assert!(
            answer.text().contains("the Host is not this server"),
            "{}",
            answer.text()
        );
    }
    for host in [format!("localhost:{port}"), format!("[::1]:{port}")] {
        assert_eq!(
            served.exchange(with_host(&host).as_bytes()).status,
            200,
            "{host}"
        );
    }
    let none = served.exchange(b"GET / HTTP/1.1\r\n\r\n");
    assert_eq!(
        (none.status, none.text()),
        (400, "the request has no Host\n".into())
    );
    let two = format!(
        "GET / HTTP/1.1\r\nHost: {0}\r\nHost: {0}\r\n\r\n",
        served.host()
    );
    assert_eq!(served.exchange(two.as_bytes()).status, 403);

    // The event stream: a foreign Origin is refused, the page's own is streamed to.
    let events = |origin: &str| {
        let request = format!(
            "GET /api/events HTTP/1.1\r\nHost: {}\r\nOrigin: {origin}\r\n\r\n",
            served.host()
        );
        served.exchange(request.as_bytes())
    };
    for origin in [
        "http://evil.example".to_string(),
        format!("http://evil.example:{port}"),
        format!("https://127.0.0.1:{port}"),
        "null".into(),
    ] {
        let answer = events(&origin);
        assert_eq!(answer.status, 403, "Origin {origin}");
        assert!(answer.text().contains("the Origin is not this server"));
    }
    let mut stream = TcpStream::connect(served.address()).unwrap();
    let own = format!(
        "GET /api/events HTTP/1.1\r\nHost: {0}\r\nOrigin: http://{0}\r\n\r\n",
        served.host()
    );
    stream.write_all(own.as_bytes()).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let mut first = vec![0u8; 4096];
    let n = stream.read(&mut first).unwrap();
    let first = String::from_utf8_lossy(&first[..n]);
    assert!(first.starts_with("HTTP/1.1 200"), "{first}");
    assert!(first.contains("text/event-stream"), "{first}");

    // A POST must come from the page; reports are closed unless the server keeps them.
    let post = format!(
        "POST /api/report HTTP/1.1\r\nHost: {}\r\nContent-Length: 0\r\n\r\n",
        served.host()
    );
    assert_eq!(served.exchange(post.as_bytes()).status, 403);
    let own_post = format!(
        "POST /api/report HTTP/1.1\r\nHost: {0}\r\nOrigin: http://{0}\r\nContent-Length: 0\r\n\r\n",
        served.host()
    );
    assert_eq!(served.exchange(own_post.as_bytes()).status, 404);
    served.assert_serving();
}

#[test]
fn malformed_oversized_and_slow_requests_are_refused_and_serving_goes_on() {
    let mut served = serve(&[]);
    let host = served.host();
    let cases: Vec<(Vec<u8>, u16)> = vec![
        (b"HELLO\r\n\r\n".to_vec(), 400),
        (b"GET / HTTP/1.1 extra\r\n\r\n".to_vec(), 400),
        (b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n".to_vec(), 405),
        (
            format!("GET / HTTP/2\r\nHost: {host}\r\n\r\n").into_bytes(),
            505,
        ),
        (
            format!("DELETE / HTTP/1.1\r\nHost: {host}\r\n\r\n").into_bytes(),
            405,
        ),
        (
            format!("POST / HTTP/1.1\r\nHost: {host}\r\nOrigin: http://{host}\r\n\r\n")
                .into_bytes(),
            405,
        ),
        (
            format!("GET /\u{e9} HTTP/1.1\r\nHost: {host}\r\n\r\n").into_bytes(),
            400,
        ),
        (
            format!("GET /?a=%ff HTTP/1.1\r\nHost: {host}\r\n\r\n").into_bytes(),
            400,
        ),
        (
            format!(
                "GET / HTTP/1.1\r\nHost: {host}\r\nX-Big: {}\r\n\r\n",
                "a".repeat(20_000)
            )
            .into_bytes(),
            431,
        ),
        (
            format!(
                "GET / HTTP/1.1\r\nHost: {host}\r\n{}\r\n",
                "X-A: b\r\n".repeat(100)
            )
            .into_bytes(),
            431,
        ),
        (
            format!("GET /{} HTTP/1.1\r\nHost: {host}\r\n\r\n", "a".repeat(5000)).into_bytes(),
            400,
        ),
        (
            format!("GET / HTTP/1.1\r\nHost: {host}\r\nContent-Length: 99999999999\r\n\r\n")
                .into_bytes(),
            413,
        ),
        (
            format!(
                "GET / HTTP/1.1\r\nHost: {host}\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"
            )
            .into_bytes(),
            501,
        ),
        (
            format!(
                "GET / HTTP/1.1\r\nHost: {host}\r\nContent-Length: 1\r\nContent-Length: 1\r\n\r\nx"
            )
            .into_bytes(),
            400,
        ),
        (b"GET / HTTP/1.1\r\nHost: a\r\n".to_vec(), 400),
        (
            b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n".to_vec(),
            400,
        ),
    ];
    for (request, want) in &cases {
        let mut stream = TcpStream::connect(served.address()).unwrap();
        // The server may answer and close before reading all of a request it refuses.
        let _ = stream.write_all(request);
        // The client says it is done, as a truncated request would.
        let _ = stream.shutdown(std::net::Shutdown::Write);
        stream
            .set_read_timeout(Some(Duration::from_secs(20)))
            .unwrap();
        let mut bytes = Vec::new();
        let _ = stream.read_to_end(&mut bytes);
        let text = String::from_utf8_lossy(&bytes);
        let status: u16 = text
            .split(' ')
            .nth(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or(0);
        assert_eq!(
            status,
            *want,
            "{:?}: {text}",
            String::from_utf8_lossy(&request[..request.len().min(60)])
        );
    }
    // A client that opens a connection and says nothing does not hold up the others, and is
    // answered 408 after the read timeout.
    let mut silent = TcpStream::connect(served.address()).unwrap();
    served.assert_serving();
    silent
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    let mut bytes = Vec::new();
    let _ = silent.read_to_end(&mut bytes);
    assert!(
        String::from_utf8_lossy(&bytes).starts_with("HTTP/1.1 408"),
        "{bytes:?}"
    );
    served.assert_serving();
}

#[test]
fn it_binds_loopback_only_unless_told_and_then_warns() {
    // 127.0.0.2 is this machine too, but not the address a loopback server listens on.
    let mut local = serve(&[]);
    assert!(TcpStream::connect(("127.0.0.2", local.port)).is_err());
    local.assert_serving();
    assert!(
        !local.running.stderr().contains("warning"),
        "{}",
        local.running.stderr()
    );

    let mut open = serve(&["--listen", "0.0.0.0"]);
    let collected = open.running.stderr.clone();
    let stderr = wait_for(
        &mut open.running,
        "serve --listen",
        Duration::from_secs(10),
        || {
            let text = collected.lock().unwrap().clone();
            text.contains("warning").then_some(text)
        },
    );
    assert!(
        stderr.contains("warning: listening on 0.0.0.0, beyond this machine's loopback"),
        "{stderr}"
    );
    let other = SocketAddr::from(([127, 0, 0, 2], open.port));
    let host = format!("127.0.0.2:{}", open.port);
    let answer = exchange_at(
        other,
        format!("GET / HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes(),
    );
    assert_eq!(answer.status, 200);
    // Even then, a name is not accepted as the Host (it could be rebound).
    let named = format!("GET / HTTP/1.1\r\nHost: myhost.lan:{}\r\n\r\n", open.port);
    assert_eq!(exchange_at(other, named.as_bytes()).status, 403);
    let unspecified = format!("GET / HTTP/1.1\r\nHost: 0.0.0.0:{}\r\n\r\n", open.port);
    assert_eq!(exchange_at(other, unspecified.as_bytes()).status, 403);
}

/// What the page is told of the kernel (`/api/layout`) is the kernel's own interface, read
/// from the WGSL by naga: every binding with its group, number, name and address space, and the
/// frame parameters' fields in order.
#[test]
fn the_layout_the_page_gets_is_the_kernels() {
    let served = serve(&[]);
    let layout: serde_json::Value =
        serde_json::from_slice(&served.get("/api/layout").body).unwrap();
    let module = naga::front::wgsl::parse_str(raytracer::gpu::shader::SOURCE).unwrap();
    let mut kernel: Vec<(u64, u64, String, &str)> = module
        .global_variables
        .iter()
        .filter_map(|(_, var)| {
            let binding = var.binding.as_ref()?;
            let kind = match var.space {
                naga::AddressSpace::Uniform => "uniform",
                naga::AddressSpace::Storage { access }
                    if access.contains(naga::StorageAccess::STORE) =>
                {
                    "storage"
                }
                naga::AddressSpace::Storage { .. } => "read-only-storage",
                // The image textures' atlas: a sampled 2D texture of floats.
                naga::AddressSpace::Handle => match module.types[var.ty].inner {
                    naga::TypeInner::Image {
                        dim: naga::ImageDimension::D2,
                        arrayed: false,
                        ..
                    } => "texture-2d",
                    // A record table: a read-only storage 2D array texture of RGBA32Uint
                    // (the page makes it a sampled one by `recordTables`, checked below).
                    naga::TypeInner::Image {
                        dim: naga::ImageDimension::D2,
                        arrayed: true,
                        class:
                            naga::ImageClass::Storage {
                                format: naga::StorageFormat::Rgba32Uint,
                                access: naga::StorageAccess::LOAD,
                            },
                    } => "records",
                    _ => "unknown handle",
                },
                _ => return None,
            };
            let name = var.name.clone().unwrap_or_default();
            Some((
                u64::from(binding.group),
                u64::from(binding.binding),
                name,
                kind,
            ))
        })
        .collect();
    kernel.sort();
    let mut told: Vec<(u64, u64, String, &str)> = layout["bindings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            (
                b["group"].as_u64().unwrap(),
                b["binding"].as_u64().unwrap(),
                b["name"].as_str().unwrap().to_string(),
                b["type"].as_str().unwrap(),
            )
        })
        .collect();
    told.sort();
    assert_eq!(told, kernel);
    let storage = kernel.iter().filter(|b| b.3.ends_with("storage")).count();
    assert!(
        storage <= 8,
        "WebGPU's default is 8 storage buffers a stage, the kernel binds {storage}"
    );
    assert_eq!(layout["limits"]["maxStorageBuffersPerShaderStage"], storage);
    let textures = kernel
        .iter()
        .filter(|b| b.3.starts_with("texture") || b.3 == "records")
        .count();
    assert!(
        textures <= 16,
        "WebGPU's default is 16 sampled textures a stage, the kernel binds {textures}"
    );
    assert_eq!(
        layout["limits"]["maxSampledTexturesPerShaderStage"],
        textures
    );
    let tables = kernel.iter().filter(|b| b.3 == "records").count();
    assert_eq!(layout["recordTables"]["storageTextures"], tables);
    let form: Vec<(String, String)> =
        serde_json::from_value(layout["recordTables"]["sampledForm"].clone()).unwrap();
    let expected: Vec<(String, String)> = raytracer::gpu::shader::SAMPLED_TABLES
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(form, expected);

    let params = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some("FrameParams"))
        .map(|(_, ty)| ty.inner.clone())
        .unwrap();
    let naga::TypeInner::Struct { members, .. } = params else {
        panic!("FrameParams is a struct")
    };
    let kernel_fields: Vec<(String, u64)> = members
        .iter()
        .map(|m| (m.name.clone().unwrap(), u64::from(m.offset)))
        .collect();
    let told_fields: Vec<(String, u64)> = layout["frameParams"]["fields"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["name"].as_str().unwrap().to_string(),
                f["offset"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(told_fields, kernel_fields);
    assert_eq!(layout["entryPoint"], module.entry_points[0].name);
}

#[test]
fn help_names_the_flags_and_hides_the_tests_one() {
    let out = binary().args(["serve", "--help"]).output().unwrap();
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).unwrap();
    for flag in [
        "--port", "--listen", "--spp", "--width", "--height", "--seed",
    ] {
        assert!(help.contains(flag), "{flag} in {help}");
    }
    assert!(help.contains("127.0.0.1"), "{help}");
    assert!(!help.contains("--report-dir"), "{help}");
}
