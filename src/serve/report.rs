//! Results a page posts back (`POST /api/report`), kept only when the server was started with
//! a directory for them (the tests' and benchmarks' way to see what a browser rendered: a
//! WebGPU canvas cannot be read back in a headless browser, the page's buffers can). Each
//! report becomes `NNNN.bin` (the body) and then `NNNN.json` (the query's fields), written under
//! temporary names and renamed, so a reader that sees the `.json` sees the whole report.

use serde_json::{Map, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

/// The most reports one server keeps.
pub const MAX_REPORTS: u64 = 10_000;

/// Where reports go.
#[derive(Debug)]
pub struct Reports {
    dir: PathBuf,
    next: AtomicU64,
}

impl Reports {
    pub fn new(dir: PathBuf) -> Reports {
        Reports {
            dir,
            next: AtomicU64::new(0),
        }
    }

    /// Saves one report: `fields` (short names and values only) and `body`.
    pub fn save(&self, fields: &[(String, String)], body: &[u8]) -> Result<u64, String> {
        let short = |s: &str| s.len() <= 64 && !s.is_empty();
        let name_ok =
            |s: &str| short(s) && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
        let mut map = Map::new();
        for (name, value) in fields {
            if !name_ok(name) || value.len() > 256 {
                return Err(format!(
                    "a report field is not a short name and value: {name:?}"
                ));
            }
            map.insert(name.clone(), Value::String(value.clone()));
        }
        let seq = self.next.fetch_add(1, Ordering::Relaxed);
        if seq >= MAX_REPORTS {
            return Err("too many reports".into());
        }
        let write = |ext: &str, bytes: &[u8]| -> Result<(), String> {
            let path = self.dir.join(format!("{seq:04}.{ext}"));
            let temp = self.dir.join(format!(".{seq:04}.{ext}.tmp"));
            std::fs::write(&temp, bytes)
                .and_then(|()| std::fs::rename(&temp, &path))
                .map_err(|err| format!("{}: {err}", path.display()))
        };
        write("bin", body)?;
        write("json", Value::Object(map).to_string().as_bytes())?;
        Ok(seq)
    }
}
