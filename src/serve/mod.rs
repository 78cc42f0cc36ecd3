//! `serve`: a local HTTP server for one page that renders the scene in the browser's WebGPU
//! with the project's own kernel. The server parses, checks and flattens the scene and sends
//! the page the bytes the native renderer uploads, the kernel's WGSL and a description of its
//! bindings; the browser renders. When the scene or a file it reads changes, an event stream
//! tells the page to fetch the new buffers; a broken scene's diagnostic is shown there.
//!
//! - `http`: requests read within bounds, responses; `guard`: the Host and Origin checks.
//! - `routes`: what is served; `state`: the scene served; `describe`: the kernel described.
//! - `report`: what a page posts back, kept for tests; `page/`: the page and its script.

mod describe;
mod guard;
pub mod http;
mod report;
mod routes;
mod state;

pub use describe::{frame_fields, frame_role, layout};
pub use guard::Guard;
pub use routes::{APP_JS, INDEX_HTML};
pub use state::Live;

use crate::live::{self, Loaded, Overrides};
use http::{HttpError, Method, Response};
use routes::{App, Reply};
use std::io::Write;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The most connections served at once; more are answered 503 and closed.
pub const MAX_CONNECTIONS: usize = 32;
/// The most event streams open at once.
pub const MAX_STREAMS: usize = 8;
/// The largest report a page may post (a 1024 × 1024 image's records).
pub const MAX_REPORT: usize = 64 << 20;
/// The most bytes, and the longest time, a refused request's connection is drained.
const LINGER_BYTES: usize = 256 * 1024;
const LINGER_TIME: Duration = Duration::from_secs(1);
/// An idle event stream sends a comment this often, so a closed page is noticed.
const KEEPALIVE: Duration = Duration::from_secs(10);

/// What to serve and where.
#[derive(Debug, Clone)]
pub struct Options {
    pub scene: PathBuf,
    pub overrides: Overrides,
    pub address: SocketAddr,
    /// Keep what the page posts to `/api/report` here (tests); otherwise that route is closed.
    pub report_dir: Option<PathBuf>,
}

/// A bound server, not yet serving.
pub struct Server {
    listener: TcpListener,
    app: Arc<App>,
    connections: Arc<AtomicUsize>,
    streams: Arc<AtomicUsize>,
}

/// The first load, the reloader, and a bound server over them.
pub fn start(options: &Options) -> Result<Server, ServeError> {
    let live = Arc::new(Live::default());
    let first = live::load(&options.scene, &options.overrides);
    print_load(&first);
    live.publish(&first);
    let reloading = live.clone();
    live::spawn_reloader(
        options.scene.clone(),
        options.overrides,
        &first,
        move |loaded: Loaded, _| {
            print_load(&loaded);
            reloading.publish(&loaded);
            eprintln!("reloaded: generation {}", reloading.lock().generation);
        },
    )
    .map_err(|err| ServeError(err.to_string()))?;
    let name = options
        .scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    Server::bind(options.address, live, name, options.report_dir.clone())
}

/// Prints a load's warnings or its report, as `check` does.
fn print_load(loaded: &Loaded) {
    match &loaded.outcome {
        Ok(ready) => eprint!("{}", ready.warnings),
        Err(broken) => eprint!("{}", broken.report),
    }
}

/// The server could not start.
#[derive(Debug, thiserror::Error)]
#[error("serve: {0}")]
pub struct ServeError(pub String);

impl Server {
    /// Binds `address` to serve `live`.
    pub fn bind(
        address: SocketAddr,
        live: Arc<Live>,
        name: String,
        report_dir: Option<PathBuf>,
    ) -> Result<Server, ServeError> {
        let listener = TcpListener::bind(address)
            .map_err(|err| ServeError(format!("cannot listen on {address}: {err}")))?;
        let address = listener
            .local_addr()
            .map_err(|err| ServeError(err.to_string()))?;
        let app = Arc::new(App {
            live,
            guard: Guard::new(address),
            name,
            reports: report_dir.map(report::Reports::new),
        });
        Ok(Server {
            listener,
            app,
            connections: Arc::default(),
            streams: Arc::default(),
        })
    }

    /// The address served.
    pub fn address(&self) -> SocketAddr {
        self.app.guard.address()
    }

    /// Serves until the process ends: one thread per connection, at most `MAX_CONNECTIONS`.
    pub fn run(self) {
        for stream in self.listener.incoming() {
            let Ok(mut stream) = stream else { continue };
            let _ = stream.set_write_timeout(Some(http::READ_TIMEOUT));
            if self.connections.fetch_add(1, Ordering::AcqRel) >= MAX_CONNECTIONS {
                self.connections.fetch_sub(1, Ordering::AcqRel);
                let busy = Response::text(503, "too many connections");
                let _ = http::write_response(&mut stream, &busy, true);
                continue;
            }
            let (app, connections, streams) = (
                self.app.clone(),
                self.connections.clone(),
                self.streams.clone(),
            );
            let spawned = std::thread::Builder::new()
                .name("serve".into())
                .spawn(move || {
                    serve_connection(&app, &streams, stream);
                    connections.fetch_sub(1, Ordering::AcqRel);
                });
            if spawned.is_err() {
                self.connections.fetch_sub(1, Ordering::AcqRel);
            }
        }
    }
}

/// Reads one request from `stream`, answers it, and closes.
fn serve_connection(app: &App, streams: &AtomicUsize, mut stream: TcpStream) {
    let _ = stream.set_read_timeout(Some(http::READ_TIMEOUT));
    let max_body = if app.reports.is_some() { MAX_REPORT } else { 0 };
    let request = match http::read_request(&mut stream, max_body) {
        Ok(request) => request,
        Err(HttpError::Gone) => return,
        Err(HttpError::Status(status, message)) => {
            let _ = http::write_response(&mut stream, &Response::text(status, message), true);
            linger(&mut stream);
            return;
        }
    };
    let with_body = request.method != Method::Head;
    match routes::handle(app, &request) {
        Reply::Response(response) => {
            let _ = http::write_response(&mut stream, &response, with_body);
        }
        Reply::Events => {
            if streams.fetch_add(1, Ordering::AcqRel) >= MAX_STREAMS {
                let busy = Response::text(503, "too many event streams");
                let _ = http::write_response(&mut stream, &busy, true);
            } else {
                let _ = events(app, &mut stream);
            }
            streams.fetch_sub(1, Ordering::AcqRel);
        }
    }
}

/// Closes a refused request's connection so that the client reads the answer: the rest of what
/// it sent (at most `LINGER_BYTES`, for at most `LINGER_TIME`) is read and dropped first, as
/// closing with unread bytes would reset the connection and lose the answer on the way.
fn linger(stream: &mut TcpStream) {
    let _ = stream.shutdown(std::net::Shutdown::Write);
    let _ = stream.set_read_timeout(Some(LINGER_TIME));
    let start = std::time::Instant::now();
    let mut drained = 0;
    let mut chunk = [0u8; 4096];
    while drained < LINGER_BYTES && start.elapsed() < LINGER_TIME {
        match std::io::Read::read(stream, &mut chunk) {
            Ok(0) | Err(_) => break,
            Ok(n) => drained += n,
        }
    }
}

/// The event stream: an event `scene` with the generation at once and after every load, a
/// comment when idle; it ends when the page goes.
fn events(app: &App, stream: &mut TcpStream) -> std::io::Result<()> {
    let head = http::head(200, "text/event-stream", None, &[]);
    stream.write_all(head.as_bytes())?;
    let mut seen = app.live.lock().generation;
    write!(
        stream,
        "retry: 500\nevent: scene\ndata: {{\"generation\":{seen}}}\n\n"
    )?;
    stream.flush()?;
    loop {
        let now = app.live.wait_after(seen, KEEPALIVE);
        if now > seen {
            seen = now;
            write!(stream, "event: scene\ndata: {{\"generation\":{seen}}}\n\n")?;
        } else {
            stream.write_all(b": idle\n\n")?;
        }
        stream.flush()?;
    }
}
