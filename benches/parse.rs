//! Parse speed: `config::parse` on a generated multi-megabyte scene-like libconfig file, with
//! `serde_json` parsing the same tree written as JSON, in the same run, as the baseline.
//!
//! Run with `cargo bench --bench parse`. It prints MB/s for both (best of several iterations,
//! to keep other load on the machine out of the figure) and their ratio.

use raytracer::config::{parse, MemoryResolver, ParseOptions};
use std::fmt::Write;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// How many spheres the generated scene holds (about 5 MB of libconfig).
const SPHERES: usize = 25_000;
const ITERATIONS: usize = 10;

/// The same scene as libconfig and as JSON.
fn generate() -> (String, String) {
    let mut cfg = String::from("# A generated scene for the parse benchmark.\n");
    cfg.push_str(
        "camera = {\n  resolution = { width = 1280; height = 720; };\n  samples = 64;\n};\n",
    );
    cfg.push_str("primitives = {\n  spheres = (\n");
    let mut json = String::from(
        r#"{"camera":{"resolution":{"width":1280,"height":720},"samples":64},"primitives":{"spheres":["#,
    );
    for i in 0..SPHERES {
        let (x, y, z) = (i as f64 * 0.5, (i % 17) as f64 - 8.0, -(i as f64) * 0.25);
        let (r, g, b) = ((i % 10) as f64 / 10.0, 0.5, 0.25);
        let name = ["Lambertian", "Metal", "Dielectric"][i % 3];
        let sep = if i + 1 < SPHERES { "," } else { "" };
        writeln!(
            cfg,
            "    {{ center = {{ x = {x:.3}; y = {y:.3}; z = {z:.3}; }}; radius = {:.3}; // sphere {i}\n      \
             material = {{ name = \"{name}\"; color = {{ r = {r:.3}; g = {g:.3}; b = {b:.3}; }}; }}; }}{sep}",
            0.5 + (i % 7) as f64 * 0.1
        )
        .expect("writing to a String");
        write!(
            json,
            r#"{{"center":{{"x":{x:.3},"y":{y:.3},"z":{z:.3}}},"radius":{:.3},"material":{{"name":"{name}","color":{{"r":{r:.3},"g":{g:.3},"b":{b:.3}}}}}}}{sep}"#,
            0.5 + (i % 7) as f64 * 0.1
        )
        .expect("writing to a String");
    }
    cfg.push_str("  );\n};\n");
    json.push_str("]}}");
    (cfg, json)
}

/// The fastest of `ITERATIONS` runs of `f`.
fn best_of(mut f: impl FnMut()) -> Duration {
    (0..ITERATIONS)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .min()
        .expect("at least one iteration")
}

fn mb_per_s(bytes: usize, time: Duration) -> f64 {
    bytes as f64 / 1e6 / time.as_secs_f64()
}

fn main() {
    let (cfg, json) = generate();
    let resolver = MemoryResolver::new();
    // Check once that both inputs are what they claim to be before timing them.
    let doc =
        parse("bench.cfg", &cfg, &resolver, ParseOptions::default()).expect("valid libconfig");
    assert_eq!(doc.root().len(), 2);
    let value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    assert_eq!(
        value["primitives"]["spheres"].as_array().map(Vec::len),
        Some(SPHERES)
    );

    let config_time = best_of(|| {
        black_box(
            parse(
                "bench.cfg",
                black_box(&cfg),
                &resolver,
                ParseOptions::default(),
            )
            .ok(),
        );
    });
    let json_time = best_of(|| {
        black_box(serde_json::from_str::<serde_json::Value>(black_box(&json)).ok());
    });
    let config_speed = mb_per_s(cfg.len(), config_time);
    let json_speed = mb_per_s(json.len(), json_time);
    println!(
        "config::parse            {:6.2} MB in {:8.2} ms: {config_speed:7.1} MB/s (best of {ITERATIONS})",
        cfg.len() as f64 / 1e6,
        config_time.as_secs_f64() * 1e3
    );
    println!(
        "serde_json (baseline)    {:6.2} MB in {:8.2} ms: {json_speed:7.1} MB/s (best of {ITERATIONS})",
        json.len() as f64 / 1e6,
        json_time.as_secs_f64() * 1e3
    );
    println!(
        "ratio: config::parse reads {:.2}x the bytes per second of serde_json, and takes {:.2}x its time for the same tree",
        config_speed / json_speed,
        config_time.as_secs_f64() / json_time.as_secs_f64()
    );
}
