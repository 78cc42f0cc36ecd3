//! `decode`: a file's bytes to text, and `read_limited`, which reads no more than the input limit.
//!
//! libconfig reads bytes: a comment may hold any of them. This parser reads text, so a sequence
//! of bytes that is not UTF-8 becomes one U+FFFD (the replacement character) and is remembered
//! by position. Inside a comment it is skipped with the comment; anywhere else (a string, a
//! token) the lexer finds it in the list and reports it, with the bytes, at its file, line and
//! column.

use std::io::Read;
use std::path::Path;

/// Bytes that are not UTF-8, replaced by U+FFFD at `at` (a byte offset in the decoded text).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Invalid {
    pub at: u32,
    /// The bytes replaced (at most 3, as UTF-8 decoding reports them), in `bytes[..len]`.
    pub bytes: [u8; 3],
    pub len: u8,
}

impl Invalid {
    /// The bytes as `\xFF\xFE`, for messages.
    pub fn escaped(&self) -> String {
        self.bytes[..usize::from(self.len)]
            .iter()
            .map(|b| format!("\\x{b:02X}"))
            .collect()
    }
}

/// The length of U+FFFD in UTF-8, which stands for each run of invalid bytes.
pub(crate) const REPLACEMENT_LEN: u32 = 3;

/// Decodes `bytes` as UTF-8, replacing each invalid sequence by U+FFFD; valid input is moved,
/// not copied.
pub(crate) fn decode(bytes: Vec<u8>) -> (String, Vec<Invalid>) {
    let bytes = match String::from_utf8(bytes) {
        Ok(text) => return (text, Vec::new()),
        Err(err) => err.into_bytes(),
    };
    let mut text = String::with_capacity(bytes.len() + 16);
    let mut invalid = Vec::new();
    let mut rest: &[u8] = &bytes;
    loop {
        match std::str::from_utf8(rest) {
            Ok(valid) => {
                text.push_str(valid);
                break;
            }
            Err(err) => {
                let (valid, after) = rest.split_at(err.valid_up_to());
                // The prefix was just checked; from_utf8 cannot fail on it.
                text.push_str(std::str::from_utf8(valid).unwrap_or_default());
                let len = err.error_len().unwrap_or(after.len()).min(3);
                let mut run = [0u8; 3];
                run[..len].copy_from_slice(&after[..len]);
                invalid.push(Invalid {
                    at: text.len() as u32,
                    bytes: run,
                    len: len as u8,
                });
                text.push(char::REPLACEMENT_CHARACTER);
                rest = &after[len..];
            }
        }
    }
    (text, invalid)
}

/// Why a file could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum ReadError {
    /// The operating system's reason.
    Io(String),
    /// The file holds more than `limit` bytes (it was read only that far, or not at all).
    TooLarge { limit: usize },
}

/// Reads the file at `path`, refusing one larger than `limit` bytes without reading more than
/// that: a regular file by its size, anything else (a pipe, a device such as `/dev/zero`) after
/// `limit` bytes.
pub(crate) fn read_limited(path: &Path, limit: usize) -> Result<Vec<u8>, ReadError> {
    let io = |err: std::io::Error| ReadError::Io(err.to_string());
    let mut file = std::fs::File::open(path).map_err(io)?;
    let size = file
        .metadata()
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map(|m| m.len());
    if size.is_some_and(|size| size > limit as u64) {
        return Err(ReadError::TooLarge { limit });
    }
    let mut bytes = Vec::with_capacity(size.map_or(0, |size| size as usize));
    file.by_ref()
        .take(limit as u64)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() == limit && file.read(&mut [0u8]).map_err(io)? > 0 {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// `limit` in words: "1 GiB", "512 KiB", "100 bytes".
pub(crate) fn size_in_words(limit: usize) -> String {
    match limit {
        n if n >= 1 << 30 && n % (1 << 30) == 0 => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn valid_text_is_kept_and_invalid_runs_become_one_replacement_each() {
        assert_eq!(decode(b"a = 1;".to_vec()), ("a = 1;".to_owned(), vec![]));
        let (text, invalid) = decode(b"# \xFF\xFE x\n\xC3".to_vec());
        assert_eq!(text, "# \u{FFFD}\u{FFFD} x\n\u{FFFD}");
        let at: Vec<(u32, String)> = invalid.iter().map(|i| (i.at, i.escaped())).collect();
        assert_eq!(
            at,
            [
                (2, "\\xFF".to_owned()),
                (5, "\\xFE".to_owned()),
                (11, "\\xC3".to_owned())
            ]
        );
        // A truncated multi-byte sequence is one run.
        let (text, invalid) = decode(b"\xE2\x82".to_vec());
        assert_eq!(
            (text.as_str(), invalid[0].escaped()),
            ("\u{FFFD}", "\\xE2\\x82".into())
        );
    }

    #[test]
    fn a_device_is_read_only_up_to_the_limit() {
        let err = read_limited(Path::new("/dev/zero"), 4096).expect_err("endless");
        assert_eq!(err, ReadError::TooLarge { limit: 4096 });
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("f.cfg");
        std::fs::write(&path, [b'#'; 4096]).expect("write");
        assert_eq!(read_limited(&path, 4096).map(|b| b.len()), Ok(4096));
        assert_eq!(
            read_limited(&path, 4095),
            Err(ReadError::TooLarge { limit: 4095 })
        );
        assert_eq!(size_in_words(1 << 30), "1 GiB");
        assert_eq!(size_in_words(4095), "4095 bytes");
    }
}
