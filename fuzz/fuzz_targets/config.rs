//! Fuzz target: `config::parse` on arbitrary UTF-8, in both modes, with an in-memory resolver
//! that offers a plain file, a self-including file and a file ending inside a string, so that
//! includes, cycles and carried-over scanner states are reached too. Every outcome is used
//! (JSON, locations, rendering) so that a panic anywhere downstream of parsing shows.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raytracer::config::{parse, to_json, MemoryResolver, ParseOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let resolver = MemoryResolver::new()
        .with_file("a.cfg", "x = 1;\n")
        .with_file("self.cfg", "@include \"self.cfg\"\n")
        .with_file("open.cfg", "s = \"open");
    for bare_words in [false, true] {
        match parse("fuzz.cfg", text, &resolver, ParseOptions { bare_words }) {
            Ok(doc) => {
                let _ = to_json(&doc);
                for setting in &doc.root {
                    let _ = doc.sources.location(setting.name_span);
                    let _ = doc.sources.location(setting.value.span);
                }
            }
            Err(err) => {
                let _ = err.to_string();
            }
        }
    }
});
