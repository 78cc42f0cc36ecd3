//! Base64 (RFC 4648, the standard alphabet, with or without `=` padding): the data of a glTF
//! buffer written inline as a `data:` URI.

/// The value of a base64 digit, or None.
fn digit(c: u8) -> Option<u32> {
    match c {
        b'A'..=b'Z' => Some(u32::from(c - b'A')),
        b'a'..=b'z' => Some(u32::from(c - b'a') + 26),
        b'0'..=b'9' => Some(u32::from(c - b'0') + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    }
}

/// The bytes `text` encodes, or the index of the first character that is not base64.
pub fn decode(text: &str) -> Result<Vec<u8>, usize> {
    let data = text.trim_end_matches('=').as_bytes();
    if data.len() % 4 == 1 {
        return Err(data.len() - 1);
    }
    let mut out = Vec::with_capacity(data.len() * 3 / 4);
    for (chunk_index, chunk) in data.chunks(4).enumerate() {
        let mut bits = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            bits |= digit(c).ok_or(chunk_index * 4 + i)? << (18 - 6 * i);
        }
        let bytes = bits.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::decode;

    #[test]
    fn decodes_with_and_without_padding_and_finds_bad_characters() {
        assert_eq!(decode("TWFu").unwrap(), b"Man");
        assert_eq!(decode("TWE=").unwrap(), b"Ma");
        assert_eq!(decode("TQ==").unwrap(), b"M");
        assert_eq!(decode("TQ").unwrap(), b"M");
        assert_eq!(decode("").unwrap(), b"");
        assert_eq!(decode("AAECAwQFBgc=").unwrap(), [0, 1, 2, 3, 4, 5, 6, 7]);
        assert_eq!(decode("TW!u"), Err(2));
        assert_eq!(decode("TWFuT"), Err(4));
    }
}
