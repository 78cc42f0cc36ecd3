//! Proof on a real scheduler: a one-node Slurm cluster (Debian's `slurm-wlm` and `munge`, which
//! `tools/test` installs) is started in a temporary directory, the scripts of `deploy/slurm/`
//! render the example scene as a job array followed by its merge job, one task is requeued
//! while it runs (as a pre-empted node's would be) and continues from its checkpoint, and the
//! merged image must equal the one-shot render bit for bit; then an animation is rendered one
//! task per few frames, each frame's image equal to that frame's one-shot render. The daemons
//! started are stopped by their process ids, whatever the outcome.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long the cluster may take to start, and a job array to end.
const START_LIMIT: Duration = Duration::from_secs(60);
const JOB_LIMIT: Duration = Duration::from_secs(240);

/// The daemons of a one-node cluster; stopped when dropped.
struct Cluster {
    dir: tempfile::TempDir,
    daemons: Vec<(&'static str, Child)>,
}

impl Cluster {
    /// Starts `munged`, `slurmctld` and `slurmd` on this host, and waits for its node.
    fn start() -> Cluster {
        let dir = tempfile::Builder::new()
            .prefix("slurm")
            .tempdir()
            .expect("a temporary directory");
        // munged wants every directory above its socket searchable by all.
        set_mode(dir.path(), 0o755);
        for sub in ["munge", "state", "spool", "log"] {
            std::fs::create_dir(dir.path().join(sub)).unwrap();
        }
        let mut cluster = Cluster {
            dir,
            daemons: Vec::new(),
        };
        cluster.start_munge();
        std::fs::write(cluster.conf(), slurm_conf(cluster.dir.path())).unwrap();
        let conf = cluster.conf();
        let conf = conf.to_str().unwrap();
        cluster.spawn("slurmctld", &["-D", "-f", conf]);
        cluster.spawn("slurmd", &["-D", "-f", conf]);
        cluster.wait_for_node();
        cluster
    }

    fn conf(&self) -> PathBuf {
        self.dir.path().join("slurm.conf")
    }

    fn start_munge(&mut self) {
        let d = self.dir.path().join("munge");
        let key = d.join("munge.key");
        let made = Command::new(program("mungekey"))
            .args(["--create", "--keyfile"])
            .arg(&key)
            .output()
            .expect("mungekey runs");
        assert!(made.status.success(), "mungekey: {}", text(&made.stderr));
        set_mode(&key, 0o600);
        let at = |name: &str| format!("{}", d.join(name).display());
        let args = [
            "-F".to_string(),
            "-f".to_string(),
            format!("--socket={}", at("munge.socket")),
            format!("--key-file={}", at("munge.key")),
            format!("--pid-file={}", at("munged.pid")),
            format!("--seed-file={}", at("munged.seed")),
            format!("--log-file={}", at("munged.log")),
        ];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        self.spawn("munged", &args);
        wait_until(START_LIMIT, "munged's socket", || {
            d.join("munge.socket").exists()
        });
    }

    /// Starts a daemon in the foreground, its output in the log directory.
    fn spawn(&mut self, name: &'static str, args: &[&str]) {
        let log = std::fs::File::create(self.dir.path().join("log").join(name)).unwrap();
        let child = Command::new(program(name))
            .args(args)
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|err| panic!("cannot start {name}: {err}"));
        self.daemons.push((name, child));
    }

    fn wait_for_node(&self) {
        wait_until(START_LIMIT, "the node to be idle", || {
            let out = self.command("sinfo").args(["-h", "-o", "%T"]).output();
            out.is_ok_and(|o| text(&o.stdout).trim() == "idle")
        });
    }

    /// A Slurm client command that talks to this cluster.
    fn command(&self, name: &str) -> Command {
        let mut c = Command::new(program(name));
        c.env("SLURM_CONF", self.conf());
        c
    }

    /// Runs a client command, which must succeed.
    fn run(&self, name: &str, args: &[&str]) -> String {
        let out = self.command(name).args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{name} {args:?}: {}{}",
            text(&out.stderr),
            self.logs()
        );
        text(&out.stdout)
    }

    /// The state of job `id` (`RUNNING`, `PENDING`, ...), empty once it has left the queue.
    fn state(&self, id: &str) -> String {
        let mut squeue = self.command("squeue");
        squeue
            .args(["-h", "-j", id, "-o", "%T"])
            .output()
            .map(|o| text(&o.stdout).trim().to_string())
            .unwrap_or_default()
    }

    /// The daemons' logs, for a failure's message.
    fn logs(&self) -> String {
        let mut all = String::new();
        for name in ["slurmctld", "slurmd"] {
            let log = std::fs::read_to_string(self.dir.path().join("log").join(name));
            let log = log.unwrap_or_default();
            let tail: Vec<&str> = log.lines().rev().take(15).collect();
            all += &format!("\n--- {name} (last lines)\n");
            for line in tail.into_iter().rev() {
                all += line;
                all.push('\n');
            }
        }
        all
    }
}

impl Drop for Cluster {
    /// Stops the daemons this test started, by their process ids, the last started first.
    fn drop(&mut self) {
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill").arg(child.id().to_string()).status();
            let deadline = Instant::now() + Duration::from_secs(10);
            while child.try_wait().ok().flatten().is_none() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(50));
            }
            if child.try_wait().ok().flatten().is_none() {
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

/// The cluster's configuration: this host as controller and only node, two CPUs, state and
/// spool under `dir`, free ports, this user as Slurm's.
fn slurm_conf(dir: &Path) -> String {
    let host = short_hostname();
    let user = text(&Command::new("id").arg("-un").output().unwrap().stdout);
    let user = user.trim();
    let at = |name: &str| dir.join(name).display().to_string();
    format!(
        "ClusterName=raytracer\n\
         SlurmctldHost={host}\n\
         SlurmctldPort={}\n\
         SlurmdPort={}\n\
         SlurmUser={user}\n\
         SlurmdUser={user}\n\
         AuthType=auth/munge\n\
         CredType=cred/munge\n\
         AuthInfo=socket={}\n\
         StateSaveLocation={}\n\
         SlurmdSpoolDir={}\n\
         SlurmctldPidFile={}\n\
         SlurmdPidFile={}\n\
         SlurmctldLogFile={}\n\
         SlurmdLogFile={}\n\
         ProctrackType=proctrack/linuxproc\n\
         TaskPlugin=task/none\n\
         SelectType=select/cons_tres\n\
         SelectTypeParameters=CR_Core\n\
         MpiDefault=none\n\
         ReturnToService=2\n\
         JobRequeue=1\n\
         NodeName={host} CPUs=2 State=UNKNOWN\n\
         PartitionName=render Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        free_port(),
        free_port(),
        at("munge/munge.socket"),
        at("state"),
        at("spool"),
        at("slurmctld.pid"),
        at("slurmd.pid"),
        at("log/slurmctld.log"),
        at("log/slurmd.log"),
    )
}

/// The host's name up to its first dot, as Slurm names nodes.
fn short_hostname() -> String {
    let name = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    name.trim().split('.').next().unwrap().to_string()
}

/// A TCP port that nothing listens on now.
fn free_port() -> u16 {
    let listener = std::net::TcpListener::bind("0.0.0.0:0").unwrap();
    listener.local_addr().unwrap().port()
}

/// The path of a program of the Slurm or munge packages: a missing one is a failure that says
/// how to install them, never a skipped test.
fn program(name: &str) -> PathBuf {
    for dir in ["/usr/sbin", "/usr/bin", "/sbin", "/bin"] {
        let path = Path::new(dir).join(name);
        if path.exists() {
            return path;
        }
    }
    panic!("{name} is not installed: run tools/test, which installs slurm-wlm and munge");
}

fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap();
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Polls `done` every 100 ms; fails naming `what` after `limit`.
fn wait_until(limit: Duration, what: &str, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `raytracer ARGS`, which must succeed.
fn raytracer(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    out
}

/// `deploy/slurm/submit ARGS --wait ...`, started: it prints the array's job id at once, and
/// ends when the merge job does.
fn submit(cluster: &Cluster, image: &str, args: &[&str]) -> (Child, String) {
    let mut child = Command::new(repo().join("deploy/slurm/submit"))
        .args(args)
        .env("SLURM_CONF", cluster.conf())
        .env("RAYTRACER", env!("CARGO_BIN_EXE_raytracer"))
        .env("CHECKPOINT", "100ms")
        .env("IMAGE", image)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    out.read_line(&mut line).unwrap();
    let array = line.trim().to_string();
    assert!(
        array.parse::<u32>().is_ok(),
        "submit printed {line:?}: {}",
        cluster.logs()
    );
    child.stdout = Some(out.into_inner());
    (child, array)
}

/// Waits for `submit --wait` to end, which it must do successfully within the limit.
fn finish(cluster: &Cluster, mut child: Child, out: &Path) {
    wait_until(JOB_LIMIT, "the merge job", || {
        child.try_wait().unwrap().is_some()
    });
    let result = child.wait_with_output().unwrap();
    let logs: String = std::fs::read_dir(out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("slurm-"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
        .collect();
    assert!(
        result.status.success(),
        "submit: {}\njob output:\n{logs}{}",
        text(&result.stderr),
        cluster.logs()
    );
}

/// The pixels of an EXR image, as the bits of their 32-bit floats.
fn exr_bits(path: &Path) -> (u32, u32, Vec<u32>) {
    let img = image::open(path)
        .unwrap_or_else(|err| panic!("{}: {err}", path.display()))
        .to_rgb32f();
    let bits = img.as_raw().iter().map(|c| c.to_bits()).collect();
    (img.width(), img.height(), bits)
}

#[test]
fn job_arrays_on_slurm_merge_into_the_one_shot_renders() {
    let cluster = Cluster::start();
    a_still_with_a_requeued_task_merges_into_the_one_shot_render(&cluster);
    an_animation_merges_each_frame_into_its_one_shot_render(&cluster);
}

fn a_still_with_a_requeued_task_merges_into_the_one_shot_render(cluster: &Cluster) {
    let work = tempfile::tempdir().unwrap();
    let scene = repo().join("scenes/example.cfg");
    let scene = scene.to_str().unwrap();
    // Four tasks of 1200 samples of 32×18 pixels: each runs for seconds on one thread, long
    // enough to be requeued after its first checkpoint (100 ms in) and before its end.
    let size = ["--width", "32", "--height", "18", "--spp", "4800"];
    let render = ["--backend", "cpu", "--threads", "1"];
    let one = work.path().join("one.exr");
    let mut args = vec!["render", scene, "-o", one.to_str().unwrap()];
    args.extend(size.iter().chain(&["--backend", "cpu"]));
    raytracer(&args);

    let out = work.path().join("still");
    let out_s = out.to_str().unwrap();
    let mut args = vec!["still", "--tasks", "4", "--wait", scene, out_s];
    args.extend(size.iter().chain(&render));
    let (child, array) = submit(cluster, "merged.exr", &args);
    let task = format!("{array}_1");
    let part = out.join("still-0001.partial.exr");
    let start = Instant::now();
    while !part.exists() {
        assert!(start.elapsed() < JOB_LIMIT, "no checkpoint of task 1");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(cluster.state(&task), "RUNNING", "task 1 ended too soon");
    cluster.run("scontrol", &["requeue", &task]);
    // A requeued job waits two minutes before it may start again; the test does not.
    wait_until(JOB_LIMIT, "task 1 to be pending", || {
        cluster.state(&task) == "PENDING"
    });
    cluster.run(
        "scontrol",
        &["update", &format!("JobId={task}"), "StartTime=now"],
    );
    finish(cluster, child, &out);

    let log = std::fs::read_to_string(out.join(format!("slurm-{array}_1.out"))).unwrap();
    assert!(
        log.contains("continuing ")
            && log.contains("still-0001.partial.exr: it holds samples 1200..")
            && !log.contains("it holds samples 1200..2400 of"),
        "task 1 did not continue from its checkpoint:\n{log}"
    );
    let merged = exr_bits(&out.join("merged.exr"));
    assert_eq!(merged.0, 32);
    assert!(
        merged == exr_bits(&one),
        "the merged image differs from the one-shot render"
    );
}

fn an_animation_merges_each_frame_into_its_one_shot_render(cluster: &Cluster) {
    let work = tempfile::tempdir().unwrap();
    let scene = repo().join("scenes/turntable.cfg");
    let scene = scene.to_str().unwrap();
    let out = work.path().join("frames");
    let out_s = out.to_str().unwrap();
    // 8 frames × 2 shards dealt out to 5 tasks: tasks render 3 or 4 parts of different frames.
    let args = [
        "animation",
        "--tasks",
        "5",
        "--shards-per-frame",
        "2",
        "--wait",
        scene,
        out_s,
        "--backend",
        "cpu",
        "--threads",
        "1",
    ];
    let child = submit(cluster, "frame-{frame}.exr", &args).0;
    finish(cluster, child, &out);
    for frame in [0, 5] {
        let one = work.path().join(format!("one-{frame}.exr"));
        let f = frame.to_string();
        raytracer(&[
            "render",
            scene,
            "--backend",
            "cpu",
            "--frame",
            &f,
            "-o",
            one.to_str().unwrap(),
        ]);
        let merged = out.join(format!("frame-{frame:04}.exr"));
        assert!(
            exr_bits(&merged) == exr_bits(&one),
            "frame {frame}: the merged image differs from the one-shot render"
        );
    }
}
