//! `.fmu` archive layout: `modelDescription.xml`, `binaries/<platform>/<id>.so`,
//! `documentation/…`, `resources/…`.

use std::io::{self, Write};
use std::path::Path;

/// One file to put into the archive.
pub struct Entry<'a> {
    /// Path inside the archive, with `/` separators.
    pub path: String,
    /// File contents.
    pub data: &'a [u8],
    /// Whether the file is executable (the shared library).
    pub executable: bool,
}

/// Writes a `.fmu` (zip, deflate) at `out` from the entries. Entries are written in the given
/// order with a fixed timestamp, so the archive is reproducible.
pub fn pack_fmu(out: &Path, entries: &[Entry<'_>]) -> io::Result<()> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let file = std::fs::File::create(out)?;
    let mut zip = zip::ZipWriter::new(file);
    let mut dirs = std::collections::BTreeSet::new();
    for e in entries {
        let mut parts: Vec<&str> = e.path.split('/').collect();
        parts.pop();
        let mut acc = String::new();
        for p in parts {
            acc.push_str(p);
            acc.push('/');
            if dirs.insert(acc.clone()) {
                let opts = zip::write::SimpleFileOptions::default()
                    .last_modified_time(zip::DateTime::default())
                    .unix_permissions(0o755);
                zip.add_directory(acc.as_str(), opts)
                    .map_err(io::Error::other)?;
            }
        }
        // Deflate at its highest level: the archive is written once and read by every import
        // (3 kB less for PathController.fmu than the default level 6, against its size budget).
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .compression_level(Some(9))
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(if e.executable { 0o755 } else { 0o644 });
        zip.start_file(e.path.as_str(), opts)
            .map_err(io::Error::other)?;
        zip.write_all(e.data)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(())
}
