//! `tools/test`, the README's test command: run with stand-ins for `dpkg-query`, `apt-get`,
//! `sudo`, `id`, `uname` and `cargo` (the only commands on its PATH besides `bash`, `dirname`,
//! `grep` and `env`), which record how they were called, and an Open Image Denoise already in place
//! (so `tools/install-oidn` only names it). It installs exactly the missing packages, after an
//! `apt-get update`, non-interactively, as root directly or else through sudo, refuses without
//! either, and then runs `cargo test`, the CPU-only build's tests and the `denoise` tests with
//! `OIDN_DIR` set, or `cargo test` with its arguments alone.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A directory of stand-in commands and the log they write.
struct Stubs {
    dir: tempfile::TempDir,
}

impl Stubs {
    /// Stand-ins for a machine where `installed` packages are installed, the user id is `uid`,
    /// and `sudo` exists when `with_sudo`.
    fn new(installed: &[&str], uid: u32, with_sudo: bool) -> Stubs {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let stubs = Stubs { dir };
        let log = stubs.log_path();
        let log = log.display();
        let installed = installed.join(" ");
        stubs.script(
            "dpkg-query",
            &format!(
                "for p in {installed}; do [ \"$p\" = \"${{@: -1}}\" ] && {{ printf 'install ok installed'; exit 0; }}; done\nexit 1"
            ),
        );
        stubs.script(
            "apt-get",
            &format!("echo \"apt-get DEBIAN_FRONTEND=${{DEBIAN_FRONTEND:-}} $*\" >> {log}"),
        );
        stubs.script("id", &format!("echo {uid}"));
        stubs.script(
            "uname",
            "case $1 in -s) echo Linux ;; -m) echo x86_64 ;; esac",
        );
        stubs.script(
            "cargo",
            &format!("echo \"cargo $* (OIDN_DIR=${{OIDN_DIR##*/raytracer-oidn/}})\" >> {log}"),
        );
        // The files `tools/install-oidn` looks for, so that it downloads nothing.
        let lib = stubs.oidn_home().join("pyoidn/oidn/lib");
        std::fs::create_dir_all(&lib).expect("the library directory");
        for file in [
            "libOpenImageDenoise.so.2.5.1",
            "libOpenImageDenoise_core.so.2.5.1",
            "libOpenImageDenoise_device_cpu.so.2.5.1",
            "libtbb.so.12",
            "libOpenImageDenoise.so",
            "libOpenImageDenoise.so.2",
        ] {
            std::fs::write(lib.join(file), "").expect("a library stand-in");
        }
        if with_sudo {
            stubs.script("sudo", &format!("echo \"sudo $1\" >> {log}\nexec \"$@\""));
        }
        for tool in ["dirname", "grep", "env", "bash"] {
            let real = ["/usr/bin", "/bin"]
                .iter()
                .map(|d| Path::new(d).join(tool))
                .find(|p| p.exists())
                .unwrap_or_else(|| panic!("no {tool} on this machine"));
            std::os::unix::fs::symlink(real, stubs.dir.path().join(tool)).expect("link");
        }
        stubs
    }

    fn log_path(&self) -> PathBuf {
        self.dir.path().join("log")
    }

    fn oidn_home(&self) -> PathBuf {
        self.dir.path().join("raytracer-oidn")
    }

    fn script(&self, name: &str, body: &str) {
        let path = self.dir.path().join(name);
        std::fs::write(&path, format!("#!/bin/bash\n{body}\n")).expect("write a stub");
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    }

    /// Runs `tools/test` with `args` and returns its output and the stand-ins' log.
    fn run(&self, args: &[&str]) -> (Output, String) {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/test");
        let out = Command::new("/bin/bash")
            .arg(script)
            .args(args)
            .env_clear()
            .env("PATH", self.dir.path())
            .env("RAYTRACER_OIDN_HOME", self.oidn_home())
            .output()
            .expect("run tools/test");
        let log = std::fs::read_to_string(self.log_path()).unwrap_or_default();
        (out, log)
    }
}

const ALL: [&str; 10] = [
    "mesa-vulkan-drivers",
    "libconfig-dev",
    "gcc",
    "binutils",
    "python3-pip",
    "slurm-wlm",
    "munge",
    "xvfb",
    "chromium",
    "xdotool",
];

/// What the stand-in `cargo` logs for a run without arguments.
const SUITE: &str = "cargo test (OIDN_DIR=pyoidn/oidn)\n\
                     cargo test --no-default-features --test cpu_only (OIDN_DIR=pyoidn/oidn)\n\
                     cargo test --features denoise --lib --test denoise --test features (OIDN_DIR=pyoidn/oidn)\n";

#[test]
fn with_everything_installed_it_only_runs_the_tests() {
    let stubs = Stubs::new(&ALL, 1000, false);
    let (out, log) = stubs.run(&[]);
    assert!(out.status.success(), "{out:?}");
    assert_eq!(log, SUITE);
    std::fs::remove_file(stubs.log_path()).expect("a log");
    let (out, log) = stubs.run(&["--test", "config"]);
    assert!(out.status.success(), "{out:?}");
    assert_eq!(log, "cargo test --test config (OIDN_DIR=pyoidn/oidn)\n");
}

#[test]
fn as_root_it_installs_the_missing_packages_without_sudo() {
    let installed = [
        "mesa-vulkan-drivers",
        "binutils",
        "python3-pip",
        "slurm-wlm",
        "xvfb",
        "chromium",
        "xdotool",
    ];
    let (out, log) = Stubs::new(&installed, 0, true).run(&[]);
    assert!(out.status.success(), "{out:?}");
    assert_eq!(
        log,
        "apt-get DEBIAN_FRONTEND= update -qq\n\
         apt-get DEBIAN_FRONTEND=noninteractive install -y -qq libconfig-dev gcc munge\n"
            .to_owned()
            + SUITE
    );
}

#[test]
fn as_a_user_it_installs_through_sudo() {
    let (out, log) = Stubs::new(&ALL[1..], 1000, true).run(&[]);
    assert!(out.status.success(), "{out:?}");
    assert_eq!(
        log,
        "sudo apt-get\n\
         apt-get DEBIAN_FRONTEND= update -qq\n\
         sudo env\n\
         apt-get DEBIAN_FRONTEND=noninteractive install -y -qq mesa-vulkan-drivers\n"
            .to_owned()
            + SUITE
    );
}

#[test]
fn as_a_user_without_sudo_it_stops_and_says_why() {
    let (out, log) = Stubs::new(&[], 1000, false).run(&[]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "tools/test: installing mesa-vulkan-drivers libconfig-dev gcc binutils python3-pip \
         slurm-wlm munge xvfb chromium xdotool needs root, and there is no sudo\n"
    );
    assert_eq!(log, "", "nothing is installed and no test runs");
}

#[test]
fn a_failed_install_stops_before_the_tests() {
    let stubs = Stubs::new(&[], 0, false);
    stubs.script("apt-get", "exit 100");
    let (out, log) = stubs.run(&[]);
    assert_eq!(out.status.code(), Some(100));
    assert_eq!(log, "");
}

#[test]
fn an_open_image_denoise_that_cannot_be_installed_stops_before_the_tests() {
    let stubs = Stubs::new(&ALL, 0, false);
    // `tools/install-oidn` fetches a wheel for Linux x86_64 only.
    stubs.script(
        "uname",
        "case $1 in -s) echo Linux ;; -m) echo aarch64 ;; esac",
    );
    let (out, log) = stubs.run(&[]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("install-oidn: the pyoidn wheel"));
    assert_eq!(log, "", "no test runs");
}
