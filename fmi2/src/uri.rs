//! `fmuResourceLocation` → directory path.
//!
//! Accepted forms (FMI 2.0 section 2.1.5 and what importers send in practice):
//! `file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path`, `file://abs/path`
//! (treated as a path, as some tools write it), each with `%XX` percent-encoding and an optional
//! trailing slash.

#![forbid(unsafe_code)]

use std::path::PathBuf;

/// Why a resource location cannot be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum UriError {
    /// Not a `file:` URI.
    NotFile(String),
    /// A `%` escape that is not two hex digits, or a non-UTF-8 result.
    BadEscape(String),
    /// A host other than empty or `localhost`.
    RemoteHost(String),
}

impl std::fmt::Display for UriError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UriError::NotFile(u) => write!(f, "resource location '{u}' is not a file: URI"),
            UriError::BadEscape(u) => write!(f, "resource location '{u}' has an invalid %-escape"),
            UriError::RemoteHost(u) => write!(f, "resource location '{u}' names a remote host"),
        }
    }
}

fn percent_decode(s: &str, whole: &str) -> Result<String, UriError> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .ok_or_else(|| UriError::BadEscape(whole.into()))?;
            let hs = std::str::from_utf8(hex).map_err(|_| UriError::BadEscape(whole.into()))?;
            let v = u8::from_str_radix(hs, 16).map_err(|_| UriError::BadEscape(whole.into()))?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| UriError::BadEscape(whole.into()))
}

/// Parses a resource-location URI into a local path (existence is not checked here).
pub fn resource_path(uri: &str) -> Result<PathBuf, UriError> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| UriError::NotFile(uri.into()))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        if after.starts_with('/') {
            after.to_string()
        } else if let Some(p) = after.strip_prefix("localhost/") {
            format!("/{p}")
        } else {
            let host = after.split('/').next().unwrap_or("");
            if host.contains(':') || after.is_empty() {
                return Err(UriError::RemoteHost(uri.into()));
            }
            // `file://abs/path` (missing third slash): read as an absolute path.
            format!("/{after}")
        }
    } else {
        rest.to_string()
    };
    Ok(PathBuf::from(percent_decode(&path, uri)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        for u in [
            "file:///tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
            "file://tmp/a%20b/resources",
        ] {
            assert_eq!(
                resource_path(u).unwrap(),
                PathBuf::from("/tmp/a b/resources"),
                "{u}"
            );
        }
        assert_eq!(
            resource_path("file:///tmp/r/").unwrap(),
            PathBuf::from("/tmp/r/")
        );
    }

    #[test]
    fn errors() {
        assert!(matches!(
            resource_path("http://x/y"),
            Err(UriError::NotFile(_))
        ));
        assert!(matches!(
            resource_path("file:///tmp/%zz"),
            Err(UriError::BadEscape(_))
        ));
        assert!(matches!(
            resource_path("file:///tmp/%4"),
            Err(UriError::BadEscape(_))
        ));
        assert!(matches!(
            resource_path("file:///tmp/%ff"),
            Err(UriError::BadEscape(_))
        ));
        assert!(matches!(
            resource_path("file://host:80/x"),
            Err(UriError::RemoteHost(_))
        ));
    }
}
