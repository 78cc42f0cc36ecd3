//! The routes: the page, its script, the kernel's WGSL and its description, the current
//! scene's description, kernel, buffers and views, the event stream, and the page's reports. Nothing
//! else is served, and no path from a request ever names a file: the table is matched whole.

use super::describe;
use super::guard::Guard;
use super::http::{Method, Request, Response};
use super::report::Reports;
use super::state::{Good, Live, View};
use crate::gpu::records::TableAccess;
use crate::gpu::{shader, specialise};
use crate::scene::MAX_RESOLUTION;
use std::sync::Arc;

/// The page, embedded in the binary.
pub const INDEX_HTML: &str = include_str!("page/index.html");
/// The page's script.
pub const APP_JS: &str = include_str!("page/app.js");

/// The security policy of the page: its own script only, requests only to the server.
const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; \
                   connect-src 'self'; img-src 'self' blob: data:; base-uri 'none'; \
                   form-action 'none'; frame-ancestors 'none'";

/// What the server knows while answering.
pub struct App {
    pub live: Arc<Live>,
    pub guard: Guard,
    /// The scene file's stem, for the page's title and saved images.
    pub name: String,
    pub reports: Option<Reports>,
}

/// What to do with a request.
pub enum Reply {
    Response(Response),
    /// Switch the connection to the event stream.
    Events,
}

/// The route's methods, or None for a path that is not served.
fn methods(path: &str) -> Option<&'static [Method]> {
    const GET: &[Method] = &[Method::Get, Method::Head];
    Some(match path {
        "/" | "/app.js" | "/kernel.wgsl" | "/api/layout" | "/api/scene" | "/api/kernel"
        | "/api/buffers" | "/api/view" | "/api/events" => GET,
        "/api/report" => &[Method::Post],
        _ => return None,
    })
}

/// Answers `request`: refuses foreign hosts and origins, unknown paths and methods.
pub fn handle(app: &App, request: &Request) -> Reply {
    if let Err(refusal) = admit(&app.guard, request) {
        return Reply::Response(refusal);
    }
    let Some(allowed) = methods(&request.path) else {
        return Reply::Response(Response::text(404, "not found"));
    };
    if !allowed.contains(&request.method) {
        let allow = if allowed.contains(&Method::Post) {
            "POST"
        } else {
            "GET, HEAD"
        };
        return Reply::Response(
            Response::text(405, "method not allowed").with_header("Allow", allow),
        );
    }
    Reply::Response(match request.path.as_str() {
        "/" => Response::new(200, "text/html; charset=utf-8", INDEX_HTML)
            .with_header("Content-Security-Policy", CSP),
        "/app.js" => Response::new(200, "text/javascript; charset=utf-8", APP_JS),
        "/kernel.wgsl" => {
            Response::new(200, "text/plain; charset=utf-8", crate::gpu::shader::SOURCE)
        }
        "/api/layout" => json(&describe::layout()),
        "/api/scene" => json(&app.live.lock().describe(&app.name)),
        "/api/kernel" => kernel(app, request),
        "/api/buffers" => buffers(app, request),
        "/api/view" => view(app, request),
        "/api/events" => return Reply::Events,
        "/api/report" => report(app, request),
        _ => unreachable!("every path of `methods` has a route"),
    })
}

/// The Host and Origin checks; a POST must carry its Origin.
fn admit(guard: &Guard, request: &Request) -> Result<(), Response> {
    let mut hosts = request.headers.iter().filter(|(n, _)| n == "host");
    match (hosts.next(), hosts.next()) {
        (Some((_, host)), None) if guard.host_ok(host) => {}
        (None, _) => return Err(Response::text(400, "the request has no Host")),
        _ => return Err(Response::text(403, "the Host is not this server")),
    }
    match request.header("origin") {
        Some(origin) if !guard.origin_ok(origin) => {
            Err(Response::text(403, "the Origin is not this server"))
        }
        None if request.method == Method::Post => Err(Response::text(
            403,
            "a POST must come from the server's own page",
        )),
        _ => Ok(()),
    }
}

fn json(value: &serde_json::Value) -> Response {
    Response::new(200, "application/json", value.to_string())
}

/// The generation asked for, which must be the one of the scene served.
fn generation(request: &Request) -> Result<u64, Response> {
    request
        .param("generation")
        .and_then(|g| g.parse().ok())
        .ok_or_else(|| Response::text(400, "give the scene's generation"))
}

/// `/api/buffers?generation=G`: the group-0 buffers of the scene of generation G.
fn buffers(app: &App, request: &Request) -> Response {
    match served(app, request) {
        Ok(good) => Response::new(200, "application/octet-stream", good.blob.clone()),
        Err(refusal) => refusal,
    }
}

/// The scene of the generation `request` names while it is the one served, or the refusal: 400
/// without a generation, 409 for one no longer served.
fn served(app: &App, request: &Request) -> Result<Arc<Good>, Response> {
    let wanted = generation(request)?;
    let good = app.live.lock().good.clone();
    good.filter(|g| g.generation == wanted)
        .ok_or_else(|| Response::text(409, "that scene is no longer served; fetch /api/scene"))
}

/// `/api/kernel?generation=G&tables=storage|sampled`: the kernel of the scene of generation G
/// as the native renderer builds it (its stack, its flags set and the code they close pruned,
/// `gpu::specialise`), written as WGSL with the record tables read as `tables` says.
fn kernel(app: &App, request: &Request) -> Response {
    let good = match served(app, request) {
        Ok(good) => good,
        Err(refusal) => return refusal,
    };
    let tables = match request.param("tables") {
        Some("storage") => TableAccess::Storage,
        Some("sampled") => TableAccess::Sampled,
        _ => return Response::text(400, "give the tables' access: storage or sampled"),
    };
    let variant = good.variant;
    let source = shader::source(variant.stack, tables);
    match specialise::wgsl(&source, shader::ENTRY_POINT, &variant.constants()) {
        Ok(code) => Response::new(200, "text/plain; charset=utf-8", code),
        Err(report) => Response::text(500, &shader::rewrite_diagnostic(&report)),
    }
}

/// `/api/view?generation=G&from=x,y,z&at=x,y,z&up=x,y,z&fov=F&width=W&height=H`: the header
/// and camera records of the scene of generation G from that camera at that size.
fn view(app: &App, request: &Request) -> Response {
    let good = match served(app, request) {
        Ok(good) => good,
        Err(refusal) => return refusal,
    };
    let view = match parse_view(request) {
        Some(view) => view,
        None => return Response::text(400, "give from, at, up (x,y,z), fov and width, height"),
    };
    if request.param("format") == Some("snippet") {
        let text = crate::live::camera_snippet(&good.camera(&view));
        return Response::new(200, "text/plain; charset=utf-8", text);
    }
    match good.view_bytes(&view) {
        Ok(bytes) => Response::new(200, "application/octet-stream", bytes),
        Err(message) => Response::text(400, &message),
    }
}

fn parse_view(request: &Request) -> Option<View> {
    let vector = |name: &str| -> Option<[f32; 3]> {
        let parts: Vec<f32> = request
            .param(name)?
            .split(',')
            .map(|p| p.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
            .collect::<Option<_>>()?;
        parts.try_into().ok()
    };
    let size = |name: &str| {
        request
            .param(name)?
            .parse::<u32>()
            .ok()
            .filter(|v| (1..=MAX_RESOLUTION).contains(v))
    };
    let vfov = request.param("fov")?.parse::<f32>().ok()?;
    (vfov > 0.0 && vfov < 180.0).then_some(())?;
    Some(View {
        from: vector("from")?,
        at: vector("at")?,
        up: vector("up")?,
        vfov,
        width: size("width")?,
        height: size("height")?,
    })
}

/// `POST /api/report?...`: kept when the server keeps reports, else not served.
fn report(app: &App, request: &Request) -> Response {
    let Some(reports) = &app.reports else {
        return Response::text(404, "not found");
    };
    match reports.save(&request.query, &request.body) {
        Ok(_) => Response::new(204, "text/plain", Vec::new()),
        Err(message) => Response::text(400, &message),
    }
}
