//! Tests of the libconfig parser (`raytracer::config`) and of `raytracer parse`.
//!
//! Most are data: `tests/config/ok/NNNN_name.cfg` holds a file that must parse, with the tree
//! it must give beside it in `NNNN_name.json` (the `parse --json` format), and
//! `tests/config/err/NNNN_name.cfg` a file that must be rejected, with the rendered error
//! (message, `file:line:col`, source line and caret) in `NNNN_name.txt`. One `check` runs them;
//! `BLESS=1 cargo test --test config` rewrites the expectations (read every rewritten file before
//! committing it). `tests/config/include/` holds files the corpus includes.
//!
//! The same corpus runs through the real C library (`tests/config/libconfig_dump.c`, built with
//! `cc -lconfig`), which must accept exactly the `ok` files and give the same values, and reject
//! the `err` files, except where the installed libconfig (1.5 on Debian) predates a 1.7/1.8
//! feature or where this parser differs on purpose: those files are listed in `LIBCONFIG_SKIPS`
//! with the reason. The expectations of the files skipped for 1.7/1.8 behaviour are derived
//! from libconfig 1.8's sources (`lib/scanner.l`, `lib/grammar.y`, `lib/util.c`), as read: the
//! comment at the top of each such file names the rule.

use raytracer::config::{
    self, parse, Diagnostic, MemoryResolver, ParseOptions, Span, ValueKind, MAX_DEPTH,
};
use serde_json::Value as Json;
use std::path::{Path, PathBuf};
use std::process::Command;

const OK: &str = "tests/config/ok";
const ERR: &str = "tests/config/err";

/// Corpus files the installed C libconfig cannot judge, and why. Each names a feature and the
/// version it differs in; `differential_against_libconfig` checks that every entry exists.
const LIBCONFIG_SKIPS: &[(&str, &str)] = &[
    ("ok/0009_trailing_commas.cfg", "trailing commas arrived in libconfig 1.7; 1.5 rejects them"),
    ("ok/0010_repeated_commas.cfg", "the 1.7 list grammar; 1.5 rejects repeated commas"),
    ("ok/0012_int_promotion.cfg", "1.5 truncates decimals beyond 32 bits; 1.7 promotes them to int64"),
    ("ok/0015_hex_promotion.cfg", "1.5 truncates hex beyond 32 bits; 1.8 promotes it to int64"),
    ("ok/0016_binary_octal.cfg", "0b/0o/0q literals arrived after 1.7; 1.5 rejects them"),
    ("ok/0021_strings_bell_escapes.cfg", "\\a \\b \\v arrived after 1.7; 1.5 keeps the backslash"),
    ("ok/0029_include_relative.cfg", "deliberate: relative includes resolve against the including file, libconfig uses its include dir"),
    ("ok/0037_comment_at_eof_without_newline.cfg", "1.7 made `#` comments a scanner state that may end at the end of the file; 1.5's rule needs a newline"),
    ("ok/0038_control_characters_are_whitespace.cfg", "\\a \\b \\v became whitespace after 1.7; 1.5 rejects them"),
    ("ok/0039_hex_suffix_after_wrap.cfg", "1.5 reads 0xFFFFFFFFL as 4294967295 and has no 0b/0o; 1.8 wraps it to -1 first"),
    ("ok/0040_include_ends_in_comment.cfg", "1.7 carries the comment state into the including file; 1.5's comment rule needs a newline"),
    ("err/0014_int_overflow.cfg", "1.5 wraps decimals beyond 64 bits; 1.7 rejects them"),
    ("err/0015_int64_overflow.cfg", "1.5's atoll saturates; 1.8 rejects integers beyond 64 bits"),
    ("err/0016_hex_overflow.cfg", "1.5's strtoul saturates; 1.8 reads at most 16 hex digits and rejects the digit after them"),
    ("err/0031_include_unterminated_name.cfg", "deliberate: libconfig silently drops the rest of the file after an unterminated `@include` name"),
    ("err/0034_nesting_limit.cfg", "deliberate: a nesting limit of 256 levels, libconfig has none"),
    ("err/0037_invalid_utf8_escape.cfg", "deliberate: strings must be UTF-8, libconfig keeps any bytes"),
    ("err/0050_non_utf8_in_string.cfg", "deliberate: strings must be UTF-8, libconfig keeps any bytes"),
    ("err/0046_hex_beyond_int64.cfg", "1.5 truncates hex to 32 bits; 1.8's strtoll rejects it beyond 0x7FFFFFFFFFFFFFFF"),
    ("err/0047_hex_long_beyond_int64.cfg", "1.5 reads 64-bit hex unsigned; 1.8's strtoll rejects it beyond 0x7FFFFFFFFFFFFFFF"),
];

fn blessing() -> bool {
    std::env::var_os("BLESS").is_some()
}

/// The `.cfg` files of a corpus directory, in name order.
fn corpus(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|err| panic!("cannot list {dir}: {err}"))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "cfg"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{dir} holds no .cfg files");
    files
}

/// Compares `actual` with the file `expected` (or rewrites it under BLESS); a mismatch is
/// returned as a message.
fn compare(expected: &Path, actual: &str) -> Result<(), String> {
    if blessing() {
        std::fs::write(expected, actual).expect("writing a blessed expectation");
        return Ok(());
    }
    let want = std::fs::read_to_string(expected).map_err(|err| {
        format!(
            "{}: {err} (run with BLESS=1 to create it)",
            expected.display()
        )
    })?;
    if want == actual {
        Ok(())
    } else {
        Err(format!(
            "{} differs:\n--- expected\n{want}\n--- actual\n{actual}",
            expected.display()
        ))
    }
}

/// Parses one corpus file and compares the outcome with its expectation.
fn check(path: &Path) -> Result<(), String> {
    let result = config::parse_file(path, ParseOptions::default());
    let is_ok = path.starts_with(OK);
    match (result, is_ok) {
        (Ok(doc), true) => {
            let json = serde_json::to_string_pretty(&config::to_json(&doc)).expect("json") + "\n";
            compare(&path.with_extension("json"), &json)
        }
        (Err(err), false) => compare(&path.with_extension("txt"), &err.render()),
        (Ok(_), false) => Err(format!("{} parsed, but must be rejected", path.display())),
        (Err(err), true) => Err(format!(
            "{} was rejected:\n{}",
            path.display(),
            err.render()
        )),
    }
}

fn check_all(dir: &str) {
    let failures: Vec<String> = corpus(dir).iter().filter_map(|p| check(p).err()).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn ok_corpus_parses_to_the_expected_trees() {
    check_all(OK);
}

#[test]
fn err_corpus_is_rejected_with_the_expected_messages() {
    check_all(ERR);
}

fn raytracer() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_raytracer"));
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command
}

#[test]
fn cli_prints_the_json_tree_and_exits_0() {
    for path in corpus(OK) {
        let out = raytracer()
            .arg("parse")
            .arg(&path)
            .arg("--json")
            .output()
            .expect("run raytracer");
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let expected = std::fs::read_to_string(path.with_extension("json")).expect("expected json");
        assert_eq!(
            String::from_utf8_lossy(&out.stdout),
            expected,
            "{}",
            path.display()
        );
    }
}

#[test]
fn cli_prints_the_rendered_error_and_exits_1() {
    for path in corpus(ERR) {
        let out = raytracer()
            .arg("parse")
            .arg(&path)
            .arg("--json")
            .output()
            .expect("run raytracer");
        assert_eq!(out.status.code(), Some(1), "{}", path.display());
        assert!(out.stdout.is_empty(), "{}: printed a tree", path.display());
        let expected = std::fs::read_to_string(path.with_extension("txt")).expect("expected text");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            expected,
            "{}",
            path.display()
        );
    }
}

#[test]
fn cli_names_a_missing_file_and_the_os_reason() {
    let out = raytracer()
        .args(["parse", "tests/config/no_such_file.cfg"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with(
            "error: cannot read `tests/config/no_such_file.cfg`: No such file or directory"
        ),
        "{stderr}"
    );
}

#[test]
fn cli_without_json_prints_an_indented_tree() {
    let out = raytracer()
        .args(["parse", "tests/config/ok/0006_groups_nested.cfg"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(
            "outer: group\n  middle: group\n    inner: group\n      deepest: string \"here\"\n"
        ),
        "{stdout}"
    );
}

/// Parses `text` as `main.cfg` with the given in-memory files.
fn parse_in_memory(
    text: &str,
    files: &[(&str, &str)],
    bare_words: bool,
) -> Result<config::Document, config::ParseError> {
    let resolver = files.iter().fold(MemoryResolver::new(), |r, (name, text)| {
        r.with_file(*name, *text)
    });
    parse("main.cfg", text, &resolver, ParseOptions { bare_words })
}

#[test]
fn bare_words_parse_in_scene_mode_only() {
    let text = "name = Lambertian;\nflag = TRUE;\nlist = (Metal, \"x\");\narr = [a, b];\n";
    let doc = parse_in_memory(text, &[], true).expect("scene mode accepts bare words");
    let kinds: Vec<ValueKind> = doc.root().iter().map(|s| s.value.kind).collect();
    assert_eq!(kinds[0], ValueKind::BareWord("Lambertian"));
    // true and false keep their meaning in every case, even where a bare word could stand.
    assert_eq!(kinds[1], ValueKind::Bool(true));
    let ValueKind::List(list) = kinds[2] else {
        panic!("a list")
    };
    let first = list.first().expect("an element");
    assert_eq!(first.kind, ValueKind::BareWord("Metal"));
    assert_eq!(first.type_name(), "bare word");
    let ValueKind::Array(arr) = kinds[3] else {
        panic!("an array")
    };
    assert_eq!(arr.len(), 2);
    // The bare word's span covers exactly the word: line 1, column 8.
    let loc = doc
        .sources
        .location(doc.root().get(0).expect("a setting").value.span);
    assert_eq!(
        (loc.file.as_str(), loc.line, loc.column),
        ("main.cfg", 1, 8)
    );
    let err = parse_in_memory(text, &[], false).expect_err("strict mode rejects bare words");
    assert_eq!(
        err.diagnostic.message,
        "expected a value, found `Lambertian`"
    );
}

#[test]
fn spans_resolve_to_the_file_they_came_from() {
    let doc = parse_in_memory(
        "a = 1;\n@include \"dir/child.cfg\"\nz = 3;\n",
        &[
            (
                "dir/child.cfg",
                "# child\n  b = 2;\n@include \"grandchild.cfg\"\n",
            ),
            ("dir/grandchild.cfg", "c = 4;\n"),
        ],
        false,
    )
    .expect("parses");
    let names: Vec<&str> = doc.root().iter().map(|s| s.name).collect();
    assert_eq!(names, ["a", "b", "c", "z"]);
    let at = |i: usize| {
        let loc = doc
            .sources
            .location(doc.root().get(i).expect("a setting").name_span);
        (loc.file, loc.line, loc.column)
    };
    assert_eq!(at(0), ("main.cfg".to_owned(), 1, 1));
    assert_eq!(at(1), ("dir/child.cfg".to_owned(), 2, 3));
    // "grandchild.cfg" resolves against dir/, the directory of the file that includes it.
    assert_eq!(at(2), ("dir/grandchild.cfg".to_owned(), 1, 1));
    assert_eq!(at(3), ("main.cfg".to_owned(), 3, 1));
    let names: Vec<&str> = doc.sources.file_names().collect();
    assert_eq!(names, ["main.cfg", "dir/child.cfg", "dir/grandchild.cfg"]);
}

#[test]
fn a_file_that_includes_itself_is_a_cycle() {
    let err = parse_in_memory(
        "@include \"main.cfg\"\n",
        &[("main.cfg", "@include \"main.cfg\"\n")],
        false,
    )
    .expect_err("a cycle");
    assert_eq!(err.diagnostic.message, "`@include` cycle");
    assert_eq!(err.diagnostic.notes, ["the cycle: main.cfg → main.cfg"]);
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for (open, close) in [("(", ")"), ("[", "]"), ("{a=", "}")] {
        let depth = 100_000;
        let text = format!("a = {}{};\n", open.repeat(depth), close.repeat(depth));
        let err = parse_in_memory(&text, &[], false).expect_err("too deep");
        assert_eq!(err.diagnostic.message, "nesting too deep");
        // The error points at the opening bracket of level MAX_DEPTH + 1.
        let loc = err.sources.location(err.diagnostic.span.expect("a span"));
        assert_eq!(loc.column as usize, 5 + MAX_DEPTH * open.len(), "{open}");
    }
    let exactly = format!("a = {}{};\n", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
    parse_in_memory(&exactly, &[], false).expect("MAX_DEPTH levels are allowed");
}

#[test]
fn diagnostics_render_warnings_and_notes() {
    let doc = parse_in_memory("width = 1280.0;\n", &[], false).expect("parses");
    let value = &doc.root().get(0).expect("a setting").value;
    let warning = Diagnostic::warning(value.span, "width should be an int")
        .with_label("a float")
        .with_note("write 1280");
    assert_eq!(
        doc.sources.render(&warning),
        "warning: width should be an int\n  ┌─ main.cfg:1:9\n  │\n1 │ width = 1280.0;\n  │         ^^^^^^ a float\n  │\n  = write 1280\n\n"
    );
    assert_eq!(value.span, Span { start: 8, end: 14 });
}

/// Builds the C dumper into a temporary directory; fails (never skips) without `cc` or
/// libconfig.
fn build_libconfig_dump(dir: &Path) -> PathBuf {
    let exe = dir.join("libconfig_dump");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/config/libconfig_dump.c");
    let out = Command::new("cc")
        .arg("-O1")
        .arg("-o")
        .arg(&exe)
        .arg(&source)
        .arg("-lconfig")
        .output()
        .unwrap_or_else(|err| panic!("cannot run `cc` ({err}): install a C compiler and libconfig with `apt-get install build-essential libconfig-dev`"));
    assert!(
        out.status.success(),
        "building the libconfig dumper failed; install libconfig with `apt-get install libconfig-dev`:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Whether two `parse --json` trees agree in names, types, values and the lines of named
/// settings. Element lines are not compared: libconfig takes them after reading one token
/// further, so a string element can report the line of whatever follows it.
fn same_tree(ours: &Json, theirs: &Json, path: &str) -> Result<(), String> {
    let field = |j: &Json, k: &str| j.get(k).cloned().unwrap_or(Json::Null);
    for key in ["name", "type"] {
        if field(ours, key) != field(theirs, key) {
            return Err(format!(
                "{path}: {key} {} vs libconfig {}",
                field(ours, key),
                field(theirs, key)
            ));
        }
    }
    if !field(ours, "name").is_null() && field(ours, "line") != field(theirs, "line") {
        return Err(format!(
            "{path}: line {} vs libconfig {}",
            field(ours, "line"),
            field(theirs, "line")
        ));
    }
    match (ours.get("children"), theirs.get("children")) {
        (Some(Json::Array(a)), Some(Json::Array(b))) => {
            if a.len() != b.len() {
                return Err(format!(
                    "{path}: {} children vs libconfig {}",
                    a.len(),
                    b.len()
                ));
            }
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                same_tree(
                    x,
                    y,
                    &format!(
                        "{path}/{}",
                        x["name"].as_str().map_or(i.to_string(), str::to_owned)
                    ),
                )?;
            }
            Ok(())
        }
        _ => {
            let (a, b) = (field(ours, "value"), field(theirs, "value"));
            let equal = match (a.as_f64(), b.as_f64()) {
                (Some(x), Some(y)) if field(ours, "type") == "float" => x == y,
                _ => a == b,
            };
            if equal {
                Ok(())
            } else {
                Err(format!("{path}: value {a} vs libconfig {b}"))
            }
        }
    }
}

#[test]
fn differential_against_libconfig() {
    let temp = tempfile::tempdir().expect("a temporary directory");
    let dump = build_libconfig_dump(temp.path());
    for (skipped, _) in LIBCONFIG_SKIPS {
        assert!(
            Path::new("tests/config").join(skipped).exists(),
            "stale skip entry {skipped}"
        );
    }
    let mut failures = Vec::new();
    let mut compared = 0;
    for path in corpus(OK).into_iter().chain(corpus(ERR)) {
        let relative = path
            .strip_prefix("tests/config")
            .expect("in the corpus")
            .to_string_lossy()
            .into_owned();
        if LIBCONFIG_SKIPS.iter().any(|(name, _)| *name == relative) {
            continue;
        }
        compared += 1;
        let out = Command::new(&dump)
            .arg(&path)
            .output()
            .expect("run the libconfig dumper");
        let ours = config::parse_file(&path, ParseOptions::default());
        match (ours, out.status.success()) {
            (Ok(doc), true) => {
                let theirs: Json =
                    serde_json::from_slice(&out.stdout).expect("the dumper prints JSON");
                if let Err(diff) = same_tree(&config::to_json(&doc), &theirs, &relative) {
                    failures.push(diff);
                }
            }
            (Err(_), false) => {}
            (Ok(_), false) => failures.push(format!(
                "{relative}: accepted here, libconfig rejects it: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            )),
            (Err(err), true) => failures.push(format!(
                "{relative}: libconfig accepts it, rejected here:\n{err}"
            )),
        }
    }
    assert!(compared > 50, "only {compared} files compared");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn comment_openers_do_not_run_across_an_include_seam() {
    // The included file ends in `/`, the including line goes on with `* c = 2; */`: libconfig
    // sees a stray `/` (its rules never match across two files), not a comment.
    let err = parse_in_memory(
        "@include \"slash.cfg\"* c = 2; */\n",
        &[("slash.cfg", "a = 1; /")],
        false,
    )
    .expect_err("a stray slash");
    assert_eq!(err.diagnostic.message, "unexpected character `/`");
    let loc = err.sources.location(err.diagnostic.span.expect("a span"));
    assert_eq!(
        (loc.file.as_str(), loc.line, loc.column),
        ("slash.cfg", 1, 8)
    );
}

#[test]
fn duplicates_are_found_in_large_groups_too() {
    // Groups past 16 settings check names through a hash map instead of a scan.
    for count in [3, 16, 17, 40] {
        let mut text: String = (0..count).map(|i| format!("s{i} = {i};\n")).collect();
        text.push_str("s2 = 0;\n");
        let err = parse_in_memory(&text, &[], false).expect_err("a duplicate");
        assert_eq!(
            err.diagnostic.message, "duplicate setting name `s2`",
            "{count} settings"
        );
        assert_eq!(err.diagnostic.notes, ["`s2` was first set at main.cfg:3:1"]);
    }
}

#[test]
fn a_huge_single_line_parses_and_converts_in_linear_time() {
    // 200 000 elements on one line: anything that counted columns per element would take
    // quadratic time here and never finish.
    let count = 200_000;
    let text = format!("a = ({});\n", vec!["1"; count].join(","));
    let doc = parse_in_memory(&text, &[], false).expect("parses");
    let json = config::to_json(&doc);
    let elements = json["children"][0]["children"].as_array().expect("a list");
    assert_eq!(elements.len(), count);
    assert_eq!(elements[count - 1]["line"], 1);
}

#[test]
fn regression_a_bare_word_that_ends_the_input_is_read_whole() {
    // nom 8.0.0's `recognize` cut names short when nothing followed them.
    let doc = parse_in_memory("word = Lambertian", &[], true).expect("parses");
    assert_eq!(
        doc.root().get(0).expect("a setting").value.kind,
        ValueKind::BareWord("Lambertian")
    );
    let doc = parse_in_memory("a = 1 trailing_name = 2", &[], false).expect("parses");
    assert_eq!(doc.root().get(1).expect("a setting").name, "trailing_name");
}

#[test]
fn bytes_that_are_not_utf8_pass_in_comments_of_included_files_and_are_located_elsewhere() {
    let resolver = MemoryResolver::new()
        .with_bytes(
            "dir/comments.cfg",
            b"# \xE9t\xE9\nb = 2; /* \xFF\n \xFE */\n".to_vec(),
        )
        .with_bytes("dir/string.cfg", b"\n  c = \"\xE9\";\n".to_vec());
    let parse = |text: &[u8]| {
        config::parse_bytes(
            "main.cfg",
            text.to_vec(),
            &resolver,
            ParseOptions::default(),
        )
    };
    let doc = parse(b"a = 1; # \x80\n@include \"dir/comments.cfg\"\n").expect("comments pass");
    let names: Vec<&str> = doc.root().iter().map(|s| s.name).collect();
    assert_eq!(names, ["a", "b"]);
    let err = parse(b"a = 1;\n@include \"dir/string.cfg\"\n").expect_err("not in a string");
    assert_eq!(
        err.diagnostic.message,
        "bytes that are not UTF-8 in a string: `\\xE9`"
    );
    let loc = err.sources.location(err.diagnostic.span.expect("a span"));
    assert_eq!(
        (loc.file.as_str(), loc.line, loc.column),
        ("dir/string.cfg", 2, 8)
    );
    // A block comment left open by an included file goes on, bytes and all, in this one.
    let resolver = MemoryResolver::new().with_file("open.cfg", "x = 1; /* open");
    let doc = config::parse_bytes(
        "main.cfg",
        b"@include \"open.cfg\"\xFF */ y = 2;\n".to_vec(),
        &resolver,
        ParseOptions::default(),
    )
    .expect("the comment carries over");
    assert_eq!(doc.root().len(), 2);
}

#[test]
fn a_long_line_is_shown_as_a_window_around_the_place_pointed_at() {
    let text = format!("a = ({}oops{});\n", "10, ".repeat(500), ", 10".repeat(500));
    let err = parse_in_memory(&text, &[], false).expect_err("a bare word");
    // The window: the 80 characters before the word, then 160 from its start.
    let shown = format!("…{}oops{}…", "10, ".repeat(20), ", 10".repeat(39));
    assert_eq!(
        err.render(),
        format!(
            "error: expected a value or `)`, found `oops`\n  ┌─ main.cfg:1:2006\n  │\n1 │ {shown}\n  │ {}^^^^ expected a value or `)`\n  │\n  = strings must be quoted: \"oops\"\n\n",
            " ".repeat(81)
        )
    );
    // Near either end of the line, the window stops there, marked on the other side only.
    let err = parse_in_memory(&format!("a = 1 2{};\n", " ".repeat(300)), &[], false)
        .expect_err("two values");
    let rendered = err.render();
    let line = rendered.lines().nth(3).expect("the source line");
    assert_eq!(line, format!("1 │ a = 1 2{}…", " ".repeat(233)));
    let err = parse_in_memory(&format!("{}a = 1 2;\n", " ".repeat(300)), &[], false)
        .expect_err("two values");
    let rendered = err.render();
    let line = rendered.lines().nth(3).expect("the source line");
    assert_eq!(line, format!("1 │ …{}a = 1 2;", " ".repeat(232)));
    assert!(rendered.contains("┌─ main.cfg:1:307\n"), "{rendered}");
}

#[test]
fn a_diagnostic_on_a_3_mb_line_renders_in_a_few_hundred_bytes() {
    let half = "1, ".repeat(500_000);
    let text = format!("a = ({half}\"x\" \"y\" 5, {half}1);\n");
    assert!(text.len() > 3_000_000);
    let err = parse_in_memory(&text, &[], false).expect_err("a missing comma");
    let rendered = err.render();
    assert!(rendered.len() < 1000, "{} bytes", rendered.len());
    assert!(
        rendered.starts_with("error: expected `,` or `)`, found `5`\n  ┌─ main.cfg:1:1500014\n"),
        "{rendered}"
    );
}

#[test]
fn texts_are_clipped_and_only_the_first_diagnostics_of_a_list_are_rendered() {
    let doc = parse_in_memory("a = 1;\n", &[], false).expect("parses");
    let span = doc.root().get(0).expect("a setting").name_span;
    let long = Diagnostic::error(span, "m".repeat(5000)).with_note("n".repeat(1001));
    let rendered = doc.sources.render(&long);
    assert!(
        rendered.starts_with(&format!("error: {}…\n", "m".repeat(1000))),
        "{rendered}"
    );
    assert!(rendered.contains(&format!("= {}…\n", "n".repeat(1000))));
    let mut many: Vec<Diagnostic> = (0..24)
        .map(|i| Diagnostic::error(span, format!("error {i}")))
        .collect();
    many.push(Diagnostic::warning(span, "a warning"));
    let rendered = doc.sources.render_all(&many);
    assert_eq!(rendered.matches("\nerror").count() + 1, 20, "{rendered}");
    assert!(rendered.starts_with("error: error 0\n"));
    assert!(rendered.contains("error: error 19\n") && !rendered.contains("error 20"));
    assert!(
        rendered.ends_with(
            "note: 4 more errors and 1 more warning not shown (at most 20 are printed)\n\n"
        ),
        "{rendered}"
    );
    assert!(!doc.sources.render_all(&many[..20]).contains("note:"));
}
