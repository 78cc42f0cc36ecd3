//! One fast pass over an OBJ file's bytes before `tobj` reads it: every face index checked
//! against the vertex data the file has (`tobj` computes with indices it has not bounded, which
//! overflows on a huge one), and the material names `usemtl` asks for. Knows nothing of the
//! rest of the format.

/// The statements that define vertex data, with what they define.
const KINDS: [(&[u8], &str); 3] = [
    (b"v", "vertex"),
    (b"vt", "texture coordinate"),
    (b"vn", "normal"),
];

/// What the pass found.
#[derive(Debug, Default, PartialEq)]
pub struct Scan {
    /// The first face index out of range (the 1-based line, and what is wrong).
    pub bad_index: Option<(u32, String)>,
    /// Every material name `usemtl` gives, once each, in file order.
    pub materials_used: Vec<String>,
}

/// A face index: its value, or None when it is not a plain integer (the parser reports
/// that); saturated far beyond any count.
fn index(word: &[u8]) -> Option<i64> {
    let (negative, digits) = match word.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, word),
    };
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let value = digits.iter().fold(0i64, |v, &d| {
        v.saturating_mul(10).saturating_add(i64::from(d - b'0'))
    });
    Some(if negative { -value } else { value })
}

/// The message for index `i` of `kind` that the file's `count` statements do not cover.
fn out_of_range(kind: usize, i: i64, count: i64, relative: bool) -> String {
    let (keyword, what) = KINDS[kind];
    format!(
        "a face refers to {what} {i}, but the file has {count} `{}` statement{}{}",
        String::from_utf8_lossy(keyword),
        if count == 1 { "" } else { "s" },
        if relative { " before it" } else { "" }
    )
}

/// Scans an OBJ file. OBJ indices are 1-based up to the number of statements of their kind in
/// the file; negative ones count back from the latest one before the face.
pub fn scan(bytes: &[u8]) -> Scan {
    let mut out = Scan::default();
    let mut seen = [0i64; 3];
    // The largest positive index of each kind, and its line: checked at the end, once the
    // counts are known (a face may name a vertex written after it).
    let mut largest = [(0i64, 0u32); 3];
    for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_number = n as u32 + 1;
        let mut words = line
            .split(|b| b.is_ascii_whitespace())
            .filter(|w| !w.is_empty());
        let Some(keyword) = words.next() else {
            continue;
        };
        if let Some(kind) = KINDS.iter().position(|(k, _)| *k == keyword) {
            seen[kind] += 1;
        } else if keyword == b"f" && out.bad_index.is_none() {
            for word in words {
                for (kind, part) in word.split(|&b| b == b'/').enumerate().take(3) {
                    let Some(i) = index(part) else {
                        continue;
                    };
                    if i < 0 && seen[kind] + i + 1 < 1 {
                        out.bad_index =
                            Some((line_number, out_of_range(kind, i, seen[kind], true)));
                    } else if i == 0 {
                        out.bad_index =
                            Some((line_number, out_of_range(kind, i, seen[kind], false)));
                    } else if i > largest[kind].0 {
                        largest[kind] = (i, line_number);
                    }
                }
            }
        } else if keyword == b"usemtl" {
            let name = String::from_utf8_lossy(&line[line.len().min(6 + position(line))..]);
            let name = name.trim();
            if !name.is_empty() && !out.materials_used.iter().any(|m| m == name) {
                out.materials_used.push(name.to_string());
            }
        }
    }
    if out.bad_index.is_none() {
        out.bad_index = (0..3)
            .find(|&k| largest[k].0 > seen[k])
            .map(|k| (largest[k].1, out_of_range(k, largest[k].0, seen[k], false)));
    }
    out
}

/// Where a line's first word starts.
fn position(line: &[u8]) -> usize {
    line.iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(line.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_checked_against_the_whole_file_and_relative_ones_against_what_precedes() {
        let ok = scan(b"v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\nvt 0 0\nf -1/1 -2/1 -3/1\n");
        assert_eq!(
            ok.bad_index, None,
            "a face may name a vertex written after it"
        );
        let far = scan(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 99999999999999999999999\n");
        assert_eq!(far.bad_index.unwrap().0, 5);
        let zero = scan(b"v 0 0 0\nf 0 1 1\n");
        assert_eq!(zero.bad_index.unwrap().0, 2);
        let relative = scan(b"v 0 0 0\nvt 0 0\nf 1/-2 1/1 1/1\nvt 1 1\n");
        assert_eq!(
            relative.bad_index,
            Some((
                3,
                "a face refers to texture coordinate -2, but the file has 1 `vt` statement \
                 before it"
                    .to_string()
            ))
        );
        let normals = scan(b"v 0 0 0\nvn 0 0 1\nf 1//1 1//2 1//1\n");
        assert_eq!(normals.bad_index.unwrap().0, 3);
    }

    #[test]
    fn usemtl_names_are_collected_once_in_order() {
        let s = scan(b"usemtl a\nf 1 1 1\n  usemtl   b c \nusemtl a\nusemtl\nv 0 0 0\n");
        assert_eq!(s.materials_used, vec!["a".to_string(), "b c".to_string()]);
    }
}
