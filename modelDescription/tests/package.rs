//! `.fmu` archives written by `package::pack_fmu`: contents, layout, reproducibility and the
//! Zopfli deflate level.

use std::io::{Cursor, Read, Write};

use model_description::package::{DEFLATE_LEVEL, Entry, pack_fmu};

/// Deterministic, compressible bytes resembling machine code and text: repeated words with
/// varying numbers.
fn sample(n: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(n);
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    while out.len() < n {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let word = ["mov", "add", "call", "ret", "lea", "jmp"][(x % 6) as usize];
        writeln!(out, "{word} r{} 0x{:x}", x % 16, (x >> 8) % 4096).unwrap();
    }
    out.truncate(n);
    out
}

fn entries(binary: &[u8]) -> Vec<Entry<'_>> {
    vec![
        Entry {
            path: "modelDescription.xml".into(),
            data: b"<fmiModelDescription/>",
            executable: false,
        },
        Entry {
            path: "binaries/linux64/Model.so".into(),
            data: binary,
            executable: true,
        },
    ]
}

fn pack(binary: &[u8], name: &str) -> Vec<u8> {
    let dir = std::env::temp_dir().join(format!("pathfmu-package-{}-{name}", std::process::id()));
    let path = dir.join("Model.fmu");
    pack_fmu(&path, &entries(binary)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    bytes
}

#[test]
fn archive_round_trips_with_layout_permissions_and_fixed_time() {
    let binary = sample(200_000);
    let bytes = pack(&binary, "roundtrip");
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    for want in [
        "modelDescription.xml",
        "binaries/",
        "binaries/linux64/",
        "binaries/linux64/Model.so",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
    let mut so = zip.by_name("binaries/linux64/Model.so").unwrap();
    assert_eq!(so.compression(), zip::CompressionMethod::Deflated);
    assert_eq!(so.unix_mode().map(|m| m & 0o777), Some(0o755));
    assert_eq!(so.last_modified(), Some(zip::DateTime::default()));
    let mut data = Vec::new();
    so.read_to_end(&mut data).unwrap();
    assert!(data == binary, "the binary does not round-trip");
    drop(so);
    let xml = zip.by_name("modelDescription.xml").unwrap();
    assert_eq!(xml.unix_mode().map(|m| m & 0o777), Some(0o644));
}

#[test]
fn archive_is_reproducible() {
    let binary = sample(50_000);
    assert!(pack(&binary, "a") == pack(&binary, "b"));
}

#[test]
fn zopfli_level_is_selected_and_beats_zlib_best() {
    // Levels 10–264 are the zip crate's Zopfli encoder; 9 is zlib's best.
    assert!(
        (10..=264).contains(&DEFLATE_LEVEL),
        "DEFLATE_LEVEL {DEFLATE_LEVEL}"
    );
    let binary = sample(200_000);
    let ours = zip::ZipArchive::new(Cursor::new(pack(&binary, "size")))
        .unwrap()
        .by_name("binaries/linux64/Model.so")
        .unwrap()
        .compressed_size();
    let mut level9 = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(9));
    level9.start_file("Model.so", opts).unwrap();
    level9.write_all(&binary).unwrap();
    let bytes = level9.finish().unwrap().into_inner();
    let zlib = zip::ZipArchive::new(Cursor::new(bytes))
        .unwrap()
        .by_name("Model.so")
        .unwrap()
        .compressed_size();
    assert!(
        ours < zlib,
        "Zopfli {ours} bytes, zlib level 9 {zlib} bytes"
    );
}
