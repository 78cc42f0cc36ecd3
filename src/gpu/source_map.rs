//! The map from the assembled shader (every `shaders/*.wgsl`, sorted by name and concatenated)
//! back to its files: which file a line of the assembled source came from, and a rewrite of a
//! rendered naga diagnostic so that it names the original file and line. `build.rs` includes this
//! file too, so it must know nothing of the rest of the crate, of wgpu or of naga.

/// One shader file inside the assembled source: its name and the assembled line (1-based) on
/// which its first line sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileStart<'a> {
    pub name: &'a str,
    pub first_line: u32,
}

/// The file and file-local line (1-based) of assembled line `line`, or None when `line` is
/// before the first file (line 0) or `files` is empty. `files` is in assembly order.
pub fn locate<'a>(files: &[FileStart<'a>], line: u32) -> Option<(&'a str, u32)> {
    let file = files.iter().rev().find(|f| f.first_line <= line)?;
    Some((file.name, line - file.first_line + 1))
}

/// Rewrites a diagnostic that naga rendered against the assembled source under the name
/// `assembled`: every `assembled:LINE:COL` becomes `file:line:COL`, and every gutter line number
/// (`12 │ ...`) becomes the file-local line, so the report reads as if the file had been compiled
/// alone.
pub fn rewrite(files: &[FileStart<'_>], assembled: &str, rendered: &str) -> String {
    let prefix = format!("{assembled}:");
    let mut out = String::with_capacity(rendered.len());
    for text in rendered.lines() {
        let text = rewrite_locations(files, &prefix, text);
        out.push_str(&rewrite_gutter(files, &text));
        out.push('\n');
    }
    out
}

/// Replaces each `prefix LINE:COL` in one line of text by the file-local location.
fn rewrite_locations(files: &[FileStart<'_>], prefix: &str, text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find(prefix) {
        out.push_str(&rest[..at]);
        let after = &rest[at + prefix.len()..];
        let digits = after.bytes().take_while(u8::is_ascii_digit).count();
        match after[..digits]
            .parse::<u32>()
            .ok()
            .and_then(|l| locate(files, l))
        {
            Some((name, line)) => {
                out.push_str(&format!("{name}:{line}"));
                rest = &after[digits..];
            }
            None => {
                out.push_str(prefix);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Replaces the line number of a source-excerpt line (`  12 │ code`) by the file-local one,
/// keeping the gutter's width so the carets underneath still line up.
fn rewrite_gutter(files: &[FileStart<'_>], text: &str) -> String {
    let Some(bar) = text.find(" │") else {
        return text.to_string();
    };
    let gutter = &text[..bar];
    let number = gutter.trim_start();
    if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
        return text.to_string();
    }
    match number.parse::<u32>().ok().and_then(|l| locate(files, l)) {
        Some((_, line)) => format!("{line:>width$}{}", &text[bar..], width = gutter.len()),
        None => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two files: `a.wgsl` on assembled lines 1..=9, `b.wgsl` from line 10 on.
    const FILES: &[FileStart<'static>] = &[
        FileStart {
            name: "shaders/a.wgsl",
            first_line: 1,
        },
        FileStart {
            name: "shaders/b.wgsl",
            first_line: 10,
        },
    ];

    #[test]
    fn an_assembled_line_maps_to_its_file_and_local_line() {
        assert_eq!(locate(FILES, 1), Some(("shaders/a.wgsl", 1)));
        assert_eq!(locate(FILES, 9), Some(("shaders/a.wgsl", 9)));
        assert_eq!(locate(FILES, 10), Some(("shaders/b.wgsl", 1)));
        assert_eq!(locate(FILES, 112), Some(("shaders/b.wgsl", 103)));
        assert_eq!(locate(FILES, 0), None);
        assert_eq!(locate(&[], 3), None);
    }

    #[test]
    fn a_rendered_diagnostic_names_the_original_file_and_lines() {
        // The shape codespan gives naga's diagnostics: a location line and numbered excerpts.
        let rendered = "error: no definition in scope for identifier: `x`\n   \
                        ┌─ wgsl:112:5\n    │\n112 │     x = 1;\n    │     ^ unknown identifier\n";
        let expected = "error: no definition in scope for identifier: `x`\n   \
                        ┌─ shaders/b.wgsl:103:5\n    │\n103 │     x = 1;\n    │     ^ unknown \
                        identifier\n";
        assert_eq!(rewrite(FILES, "wgsl", rendered), expected);
    }
}
