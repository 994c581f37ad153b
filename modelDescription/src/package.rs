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

/// The `zip` crate's deflate level for every file: levels 10–264 select its Zopfli encoder with
/// level − 9 iterations, which writes ordinary deflate streams (any unzip reads them) that are
/// smaller than zlib's best level 9. The archive is written once and read by every import, so
/// the slower compression is paid once: measured on PathController.fmu at 44d6e09 (1,498,526
/// bytes at level 9): level 10 (1 iteration) 1,447,982, level 14 (5 iterations) 1,444,242,
/// level 24 (15) 1,444,096 bytes; `cargo xtask fmu` with both FMUs up to date 0.9 s at level 9,
/// 13–14 s at levels 10 and 14, 19 s at level 24 (2 shared cores).
pub const DEFLATE_LEVEL: i64 = 14;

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
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .compression_level(Some(DEFLATE_LEVEL))
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(if e.executable { 0o755 } else { 0o644 });
        zip.start_file(e.path.as_str(), opts)
            .map_err(io::Error::other)?;
        zip.write_all(e.data)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(())
}
