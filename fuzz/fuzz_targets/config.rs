//! Fuzz target: `config::parse_bytes` on arbitrary bytes (UTF-8 or not), in both modes, with an
//! in-memory resolver that offers a plain file, a self-including file, a file ending inside a
//! string, one ending inside a comment and one with bytes that are not UTF-8, so that includes,
//! cycles and carried-over scanner states are reached too. Every outcome is used (JSON, every
//! value's location, rendering) so that a panic anywhere downstream of parsing shows.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raytracer::config::{parse_bytes, to_json, Document, MemoryResolver, ParseOptions, Value};
use raytracer::config::{Diagnostic, ValueKind};

/// Visits every value under `value`, locating and rendering a diagnostic at each.
fn visit(doc: &Document, value: &Value) {
    let _ = doc.sources.location(value.span);
    let _ = doc.sources.render(&Diagnostic::error(value.span, "here").with_label("this"));
    match value.kind {
        ValueKind::Group(settings) => {
            for s in settings {
                assert_eq!(s.name.len() as u32, s.name_span.end - s.name_span.start);
                visit(doc, &s.value);
            }
        }
        ValueKind::Array(values) | ValueKind::List(values) => {
            for v in values {
                visit(doc, &v);
            }
        }
        _ => {}
    }
}

fuzz_target!(|data: &[u8]| {
    let resolver = MemoryResolver::new()
        .with_file("a.cfg", "x = 1;\n")
        .with_file("self.cfg", "@include \"self.cfg\"\n")
        .with_file("open.cfg", "s = \"open")
        .with_file("comment.cfg", "y = 2; # open")
        .with_bytes("bytes.cfg", b"# \xFF\nz = \"\xFE\";\n".to_vec());
    for bare_words in [false, true] {
        match parse_bytes("fuzz.cfg", data.to_vec(), &resolver, ParseOptions { bare_words }) {
            Ok(doc) => {
                let _ = to_json(&doc);
                for setting in doc.root() {
                    let _ = doc.sources.location(setting.name_span);
                    visit(&doc, &setting.value);
                }
            }
            Err(err) => {
                let _ = err.to_string();
            }
        }
    }
});
