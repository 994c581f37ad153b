//! `fmuResourceLocation` → directory path.
//!
//! Accepted forms (FMI 2.0 section 2.1.5 and what importers send in practice):
//! `file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path`, `file://abs/path`
//! (treated as a path, as some tools write it), each with an optional trailing slash.
//!
//! The path is read percent-encoded (RFC 8089/3986: `%20` is a space, `%25` a percent sign).
//! Some importers pass the path unencoded instead, so that a directory named `100% a b` arrives
//! as `file:///…/100% a b/resources`: [`resolve`] takes the decoded path if that directory
//! exists, else the raw path if that one does, and says which it took.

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

/// The path of a `file:` URI as written (scheme and host removed, not decoded).
fn raw_path(uri: &str) -> Result<String, UriError> {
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
    Ok(path)
}

/// Parses a resource-location URI into a local path, percent-decoded (existence is not
/// checked here).
pub fn resource_path(uri: &str) -> Result<PathBuf, UriError> {
    Ok(PathBuf::from(percent_decode(&raw_path(uri)?, uri)?))
}

/// What a resource location names on this machine.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Resolved {
    /// An existing directory; `encoded` tells whether the URI was read percent-encoded
    /// (RFC 8089) or, because only that directory exists, as the raw path.
    Dir {
        /// The directory.
        path: PathBuf,
        /// Read percent-decoded (true) or raw (false).
        encoded: bool,
    },
    /// A well-formed location of a directory that does not exist (the FMU has no resources).
    Missing(PathBuf),
    /// Something that exists but is not a directory.
    NotADirectory(PathBuf),
}

/// Resolves a resource location: the percent-decoded path if that directory exists, else the
/// raw path if that directory exists, else what the decoded path is. A URI that is not a local
/// `file:` URI, or whose `%`-escapes are invalid while no raw directory exists, is an error.
pub fn resolve(uri: &str) -> Result<Resolved, UriError> {
    let raw = raw_path(uri)?;
    let decoded = percent_decode(&raw, uri).map(PathBuf::from);
    if let Ok(p) = &decoded
        && p.is_dir()
    {
        return Ok(Resolved::Dir {
            path: p.clone(),
            encoded: true,
        });
    }
    let raw = PathBuf::from(raw);
    if decoded.as_ref() != Ok(&raw) && raw.is_dir() {
        return Ok(Resolved::Dir {
            path: raw,
            encoded: false,
        });
    }
    let p = decoded?;
    Ok(if p.exists() {
        Resolved::NotADirectory(p)
    } else {
        Resolved::Missing(p)
    })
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

    /// A fresh directory under the temp dir whose name needs encoding, removed on drop.
    struct Temp(PathBuf);
    impl Temp {
        fn new(name: &str) -> Temp {
            let p = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
            std::fs::create_dir_all(p.join("resources")).unwrap();
            Temp(p)
        }
    }
    impl Drop for Temp {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn resolve_prefers_the_decoded_path_and_falls_back_to_the_raw_one() {
        let t = Temp::new("pathfmu uri 100% a%20b");
        let dir = t.0.join("resources");
        let raw = format!("file://{}", dir.display());
        // Raw '%' followed by a space: not a valid escape; the raw directory exists.
        assert_eq!(
            resolve(&raw),
            Ok(Resolved::Dir {
                path: dir.clone(),
                encoded: false
            })
        );
        let encoded = raw.replace('%', "%25").replace(' ', "%20");
        assert_eq!(
            resolve(&encoded),
            Ok(Resolved::Dir {
                path: dir.clone(),
                encoded: true
            })
        );
        // A valid escape that decodes to a path that does not exist ("a b"): the raw "a%20b".
        let u = Temp::new("pathfmu uri x%20y");
        let dir = u.0.join("resources");
        assert_eq!(
            resolve(&format!("file://{}", dir.display())),
            Ok(Resolved::Dir {
                path: dir,
                encoded: false
            })
        );
    }

    #[test]
    fn resolve_tells_missing_from_not_a_directory() {
        let t = Temp::new("pathfmu uri plain");
        let missing = t.0.join("nothing here");
        assert_eq!(
            resolve(&format!("file://{}", missing.display())),
            Ok(Resolved::Missing(missing))
        );
        let file = t.0.join("a file");
        std::fs::write(&file, b"x").unwrap();
        assert_eq!(
            resolve(&format!("file://{}", file.display())),
            Ok(Resolved::NotADirectory(file))
        );
        assert!(matches!(
            resolve("file:///nonexistent-pathfmu/%zz"),
            Err(UriError::BadEscape(_))
        ));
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
