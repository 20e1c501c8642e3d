//! Compact embedding of numeric arrays in the page: little-endian `f32` values
//! encoded as standard base64 (RFC 4648 §4, with padding), decoded in the page
//! by `atob` into a `Float32Array`. Four bytes per number (5.33 characters)
//! instead of up to 24 characters of decimal text; `f32` keeps 7 significant
//! digits, far below a pixel at any zoom the viewer offers.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 of `bytes`, padded with `=`.
pub fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decode standard padded base64; None on any character outside the alphabet
/// or a length that is not a multiple of four.
pub fn unbase64(text: &str) -> Option<Vec<u8>> {
    let s = text.as_bytes();
    if !s.len().is_multiple_of(4) {
        return None;
    }
    let val = |c: u8| ALPHABET.iter().position(|&a| a == c).map(|v| v as u32);
    let mut out = Vec::with_capacity(s.len() / 4 * 3);
    for quad in s.chunks(4) {
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 {
            return None;
        }
        let mut n = 0u32;
        for &c in &quad[..4 - pad] {
            n = (n << 6) | val(c)?;
        }
        n <<= 6 * pad as u32;
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    Some(out)
}

/// `values` as little-endian `f32`, base64-encoded. Non-finite values stay
/// non-finite (NaN, ±∞ are representable in `f32`); finite values beyond the
/// `f32` range become ±∞.
pub fn encode_f32(values: impl IntoIterator<Item = f64>) -> String {
    let mut bytes = Vec::new();
    for v in values {
        bytes.extend_from_slice(&(v as f32).to_le_bytes());
    }
    base64(&bytes)
}

/// Inverse of [`encode_f32`]; None if the text is not base64 of whole `f32`s.
pub fn decode_f32(text: &str) -> Option<Vec<f32>> {
    let bytes = unbase64(text)?;
    if !bytes.len().is_multiple_of(4) {
        return None;
    }
    Some(
        bytes
            .chunks(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10 test vectors.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
            assert_eq!(unbase64(coded).unwrap(), plain.as_bytes());
        }
        assert!(unbase64("Zm9").is_none());
        assert!(unbase64("Zm9*").is_none());
    }

    #[test]
    fn f32_round_trip_is_exact_in_f32_and_within_f32_epsilon_of_f64() {
        let xs = [
            0.0, -0.0, 1.0, -2.5, 1e-30, 3.0e38, 0.1, 123456.789, -7.25e-3,
        ];
        let back = decode_f32(&encode_f32(xs)).unwrap();
        assert_eq!(back.len(), xs.len());
        for (x, b) in xs.iter().zip(&back) {
            assert_eq!(*b, *x as f32);
            assert!((f64::from(*b) - x).abs() <= 6e-8 * x.abs(), "{x} -> {b}");
        }
        let odd = decode_f32(&encode_f32([f64::NAN, f64::INFINITY, 1e300])).unwrap();
        assert!(odd[0].is_nan() && odd[1] == f32::INFINITY && odd[2] == f32::INFINITY);
    }
}
