//! The by-value FMU state format: portable across processes, checked before it is trusted.
//!
//! Layout: `b"QDDOTFMU"`, format version (u32 LE), GUID length (u32 LE) and GUID bytes,
//! payload length (u64 LE), CRC-32 of the payload (u32 LE), payload (postcard). A state with
//! another GUID, a wrong length, a bad checksum or an undecodable payload is refused.

use crate::model::ModelError;
use serde::{Serialize, de::DeserializeOwned};

const MAGIC: &[u8; 8] = b"QDDOTFMU";
const VERSION: u32 = 1;

/// Encode `value` for the FMU with `guid` into `out` (cleared first; its capacity is reused).
pub fn encode<T: Serialize>(guid: &str, value: &T, out: &mut Vec<u8>) -> Result<(), ModelError> {
    let payload = postcard::to_stdvec(value)
        .map_err(|e| ModelError::error(format!("cannot serialise the FMU state: {e}")))?;
    out.clear();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(())
}

/// Check the header of a serialised state without decoding the payload.
pub fn check<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], ModelError> {
    let bad = |why: &str| ModelError::error(format!("refused FMU state: {why}"));
    let mut r = bytes;
    let mut take = |n: usize| -> Result<&[u8], ModelError> {
        if r.len() < n {
            return Err(bad(&format!("truncated ({} bytes)", bytes.len())));
        }
        let (a, b) = r.split_at(n);
        r = b;
        Ok(a)
    };
    if take(8)? != MAGIC {
        return Err(bad("not a qddot FMU state (bad magic)"));
    }
    let version = u32::from_le_bytes(take(4)?.try_into().map_err(|_| bad("header"))?);
    if version != VERSION {
        return Err(bad(&format!(
            "format version {version}, expected {VERSION}"
        )));
    }
    let glen = u32::from_le_bytes(take(4)?.try_into().map_err(|_| bad("header"))?) as usize;
    if glen > 256 {
        return Err(bad("corrupted header"));
    }
    if take(glen)? != guid.as_bytes() {
        return Err(bad("it belongs to another FMU (GUID differs)"));
    }
    let plen = u64::from_le_bytes(take(8)?.try_into().map_err(|_| bad("header"))?);
    let crc = u32::from_le_bytes(take(4)?.try_into().map_err(|_| bad("header"))?);
    let payload = r;
    if payload.len() as u64 != plen {
        return Err(bad(&format!(
            "size {} does not match the header's {plen}",
            payload.len()
        )));
    }
    if crc32fast::hash(payload) != crc {
        return Err(bad("checksum mismatch (corrupted bytes)"));
    }
    Ok(payload)
}

/// Decode a state encoded by [`encode`].
pub fn decode<T: DeserializeOwned>(guid: &str, bytes: &[u8]) -> Result<T, ModelError> {
    let payload = check(guid, bytes)?;
    postcard::from_bytes(payload)
        .map_err(|e| ModelError::error(format!("refused FMU state: undecodable payload ({e})")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_refusals() {
        let v = (1.5f64, vec![1u32, 2, 3], String::from("x"));
        let mut b = Vec::new();
        encode("{g}", &v, &mut b).unwrap();
        let back: (f64, Vec<u32>, String) = decode("{g}", &b).unwrap();
        assert_eq!(back, v);
        assert!(
            decode::<(f64, Vec<u32>, String)>("{h}", &b)
                .unwrap_err()
                .message
                .contains("GUID")
        );
        let mut c = b.clone();
        let last = c.len() - 1;
        c[last] ^= 0x55;
        assert!(
            decode::<(f64, Vec<u32>, String)>("{g}", &c)
                .unwrap_err()
                .message
                .contains("checksum")
        );
        assert!(decode::<(f64, Vec<u32>, String)>("{g}", &b[..b.len() - 1]).is_err());
        assert!(decode::<(f64, Vec<u32>, String)>("{g}", &[]).is_err());
        let mut d = b.clone();
        d.push(0);
        assert!(
            decode::<(f64, Vec<u32>, String)>("{g}", &d)
                .unwrap_err()
                .message
                .contains("size")
        );
    }
}
