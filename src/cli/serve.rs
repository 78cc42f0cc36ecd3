//! `raytracer serve SCENE [--port N]`: serves a page that renders the scene in the browser's
//! WebGPU, reloading it when the scene file changes. Glue over `crate::serve`.

use super::live_args::LiveArgs;
use crate::serve::{self, Options};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `raytracer serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// The scene file to serve; it and every file it includes are watched.
    pub scene: PathBuf,
    /// The port to listen on (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Listen on this address instead of 127.0.0.1. Anyone who can reach the address can
    /// then see the scene; a warning says so. Requests must still name the server by an IP
    /// address or `localhost` in their Host header (a defence against DNS rebinding).
    #[arg(long, value_name = "ADDRESS")]
    pub listen: Option<IpAddr>,
    #[command(flatten)]
    pub live: LiveArgs,
    /// Keep what the page posts to /api/report in DIR (for tests and benchmarks).
    #[arg(long, value_name = "DIR", hide = true)]
    pub report_dir: Option<PathBuf>,
}

/// Runs `raytracer serve` until interrupted.
pub fn run(args: &ServeArgs) -> anyhow::Result<ExitCode> {
    let ip = args.listen.unwrap_or(IpAddr::V4(Ipv4Addr::LOCALHOST));
    if !ip.is_loopback() {
        eprintln!(
            "warning: listening on {ip}, beyond this machine's loopback: anyone who can reach \
             it can read the scene"
        );
    }
    let options = Options {
        scene: args.scene.clone(),
        overrides: args.live.overrides(),
        address: SocketAddr::new(ip, args.port),
        report_dir: args.report_dir.clone(),
    };
    let server = serve::start(&options)?;
    let address = server.address();
    let host = if ip.is_loopback() {
        format!("127.0.0.1:{}", address.port())
    } else {
        address.to_string()
    };
    println!(
        "serving {} at http://{host}/ (Ctrl-C stops)",
        args.scene.display()
    );
    use std::io::Write as _;
    let _ = std::io::stdout().flush();
    server.run();
    Ok(ExitCode::SUCCESS)
}
