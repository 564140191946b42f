//! `fmuResourceLocation` is a URI (FMI 2.0 §2.1.5). Masters send `file:///tmp/x/resources`,
//! `file:/tmp/x`, `file://localhost/tmp/x`, four slashes (`file:////tmp/x`, ecos) and
//! percent-encoded characters (`%20`, `%7B`). Decode it properly; never just strip `file://`.

use std::path::PathBuf;

/// Decode a `file:` URI into a local path; `None` for other schemes, remote hosts or bad escapes.
pub fn uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority form: file://host/path, file:///path, file:////path
        if after.starts_with('/') {
            after.trim_start_matches('/')
        } else {
            let (host, p) = after.split_once('/').unwrap_or((after, ""));
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            p.trim_start_matches('/')
        }
    } else {
        rest.trim_start_matches('/')
    };
    let decoded = percent_decode(path)?;
    Some(PathBuf::from(format!("/{decoded}")))
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_what_masters_send() {
        let p = |s: &str| uri_to_path(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(
            p("file:///tmp/a/resources").as_deref(),
            Some("/tmp/a/resources")
        );
        assert_eq!(
            p("file:/tmp/a/resources/").as_deref(),
            Some("/tmp/a/resources/")
        );
        assert_eq!(
            p("file:////tmp/ecos_x/resources").as_deref(),
            Some("/tmp/ecos_x/resources")
        );
        assert_eq!(p("file://localhost/tmp/a").as_deref(), Some("/tmp/a"));
        assert_eq!(
            p("file:///tmp/with%20space/%7Bguid%7D").as_deref(),
            Some("/tmp/with space/{guid}")
        );
        assert_eq!(p("http://x/y"), None);
        assert_eq!(p("file://otherhost/tmp"), None);
        assert_eq!(p("file:///bad%zz"), None);
        assert_eq!(p("file:///truncated%2"), None);
    }
}
