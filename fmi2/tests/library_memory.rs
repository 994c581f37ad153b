//! The FMU allocator: the runtime buffers created by `create_runtime_buffers` (the stdout
//! writer) come from the library's arena, once; everything else from the system allocator and
//! back to it. A plain `main` (no test harness), so that nothing has used stdout before.

use fmi2::abi::{LibraryAllocator, arena_bytes_used, create_runtime_buffers};
use std::io::Write;

#[global_allocator]
static ALLOCATOR: LibraryAllocator = LibraryAllocator;

fn main() {
    assert_eq!(
        arena_bytes_used(),
        0,
        "nothing in the arena before the first instantiate"
    );
    create_runtime_buffers();
    let used = arena_bytes_used();
    // Rust's stdout is a line writer with a 1 KiB buffer.
    assert!(
        (1024..=4096).contains(&used),
        "the stdout writer's buffer is in the arena: {used} bytes"
    );
    create_runtime_buffers();
    assert_eq!(arena_bytes_used(), used, "created once per loaded library");

    // Ordinary allocations (allocate, grow, shrink, free) leave the arena alone.
    let mut blocks: Vec<Vec<u64>> = Vec::new();
    for k in 0..1000 {
        let mut v = vec![k as u64; 1 + k % 97];
        v.extend_from_slice(&[7; 300]);
        v.shrink_to_fit();
        blocks.push(v);
    }
    blocks.retain(|b| b[0] % 2 == 0);
    assert_eq!(blocks.len(), 500);
    assert!(blocks.iter().all(|b| b.len() > 300 && b[300] == 7));
    drop(blocks);
    assert_eq!(arena_bytes_used(), used);

    // stdout works through its arena buffer, lines longer than the buffer included.
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "library_memory: stdout buffer in the arena ({used} bytes)"
    )
    .expect("stdout");
    writeln!(out, "{}", "x".repeat(3000)).expect("a line longer than the buffer");
    out.flush().expect("flush");
    assert_eq!(arena_bytes_used(), used);
    println!("library_memory: ok");
}
