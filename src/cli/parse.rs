//! `raytracer parse`: a libconfig file's value tree, as JSON (`--json`) or as an indented tree.
//!
//! Parsing is strict libconfig: bare words are errors here, unlike in scene files.

use super::print::{eprint, print};
use crate::config::{self, Document, ParseOptions, Value, ValueKind};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `raytracer parse`.
#[derive(Debug, clap::Args)]
pub struct ParseArgs {
    /// The libconfig file to read.
    pub file: PathBuf,
    /// Print the tree as JSON: each setting `{"name", "type", "line", "value"}`, aggregates
    /// with `"children"`.
    #[arg(long)]
    pub json: bool,
}

/// Runs `raytracer parse`: exit 0 with the tree on stdout, or 1 with the error on stderr.
pub fn run(args: &ParseArgs) -> anyhow::Result<ExitCode> {
    let doc = match config::parse_file(&args.file, ParseOptions::default()) {
        Ok(doc) => doc,
        Err(err) => {
            eprint(&err.render());
            return Ok(ExitCode::from(1));
        }
    };
    if args.json {
        print(&(serde_json::to_string_pretty(&config::to_json(&doc))? + "\n"))?;
    } else {
        print(&tree(&doc))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The document as an indented tree, one setting or element per line.
fn tree(doc: &Document) -> String {
    let mut out = String::new();
    for setting in doc.root() {
        node(&mut out, 0, Some(setting.name), &setting.value);
    }
    out
}

fn node(out: &mut String, depth: usize, name: Option<&str>, value: &Value) {
    let indent = "  ".repeat(depth);
    let label = name.map_or_else(|| "-".to_owned(), |n| format!("{n}:"));
    let scalar = match &value.kind {
        ValueKind::Group(settings) => {
            out.push_str(&format!("{indent}{label} group\n"));
            for s in settings {
                node(out, depth + 1, Some(s.name), &s.value);
            }
            return;
        }
        ValueKind::Array(values) | ValueKind::List(values) => {
            out.push_str(&format!("{indent}{label} {}\n", value.type_name()));
            for v in values {
                node(out, depth + 1, None, &v);
            }
            return;
        }
        ValueKind::Int(i) => i.to_string(),
        ValueKind::Int64(i) => format!("{i}L"),
        ValueKind::Float(f) => format!("{f:?}"),
        ValueKind::Bool(b) => b.to_string(),
        ValueKind::String(s) | ValueKind::BareWord(s) => format!("{s:?}"),
    };
    out.push_str(&format!("{indent}{label} {} {scalar}\n", value.type_name()));
}
