//! Memory that goes away with the library: the FMU's global allocator.
//!
//! Rust's standard library creates a few process-wide objects on first use and frees them only
//! on an executable's exit path, never when a shared library is unloaded: above all the stdout
//! writer with its 1 KiB line buffer, which clarabel's solver constructor creates (its print
//! target defaults to stdout even when it prints nothing). Inside an FMU loaded and unloaded
//! per run (fmpy's `simulate_fmu` extracts and loads a fresh copy each time) every such object
//! would be lost memory at each `dlclose`.
//!
//! [`LibraryAllocator`] forwards to the system allocator, except while [`create_runtime_buffers`]
//! runs (once per loaded library, at the first `fmi2Instantiate`): the allocations made then —
//! the stdout writer's buffer — come from a small arena inside the library's own image (`.bss`),
//! which the loader unmaps with the library. Arena blocks are never freed individually; a
//! reallocation moves the block to the system allocator. Allocations that do not fit fall back
//! to the system allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::UnsafeCell;
use std::sync::Once;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

const ARENA_BYTES: usize = 4096;

#[repr(C, align(64))]
struct Arena(UnsafeCell<[u8; ARENA_BYTES]>);

// SAFETY: disjoint ranges of the arena are handed out by an atomic bump pointer; the arena
// itself is never read or written through a shared reference.
unsafe impl Sync for Arena {}

static ARENA: Arena = Arena(UnsafeCell::new([0; ARENA_BYTES]));
/// Bytes of the arena handed out so far.
static USED: AtomicUsize = AtomicUsize::new(0);
/// Whether allocations currently come from the arena.
static ACTIVE: AtomicBool = AtomicBool::new(false);

fn arena_base() -> usize {
    ARENA.0.get() as usize
}

fn in_arena(p: *mut u8) -> bool {
    let a = p as usize;
    a >= arena_base() && a < arena_base() + ARENA_BYTES
}

/// A block of the arena for `layout`, or null if it does not fit.
fn arena_alloc(layout: Layout) -> *mut u8 {
    let base = arena_base();
    let mut used = USED.load(Ordering::Relaxed);
    loop {
        let start = (base + used).next_multiple_of(layout.align()) - base;
        let Some(end) = start.checked_add(layout.size()) else {
            return std::ptr::null_mut();
        };
        if end > ARENA_BYTES {
            return std::ptr::null_mut();
        }
        match USED.compare_exchange_weak(used, end, Ordering::AcqRel, Ordering::Relaxed) {
            // The arena's memory is zero-initialised `.bss`; the caller owns [start, end).
            Ok(_) => return ARENA.0.get().cast::<u8>().wrapping_add(start),
            Err(now) => used = now,
        }
    }
}

/// The FMU's global allocator (see the module documentation). An FMU crate declares it with
/// `#[global_allocator] static ALLOCATOR: fmi2::abi::LibraryAllocator = fmi2::abi::LibraryAllocator;`.
pub struct LibraryAllocator;

// SAFETY: every block comes either from `System` (and goes back to it) or from a disjoint range
// of the arena (never freed, never handed out twice); `in_arena` tells the two apart.
unsafe impl GlobalAlloc for LibraryAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ACTIVE.load(Ordering::Acquire) {
            let p = arena_alloc(layout);
            if !p.is_null() {
                return p;
            }
        }
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if !in_arena(ptr) {
            // SAFETY: a block of `System` with this layout.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if !in_arena(ptr) {
            // SAFETY: a block of `System` with this layout.
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        // SAFETY: `new_size` with the old alignment is a valid layout (GlobalAlloc contract).
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        // SAFETY: forwarded with a valid layout.
        let moved = unsafe { System.alloc(new_layout) };
        if !moved.is_null() {
            // SAFETY: both blocks are valid for the smaller of the two sizes and do not overlap.
            unsafe { std::ptr::copy_nonoverlapping(ptr, moved, layout.size().min(new_size)) };
        }
        moved
    }
}

/// Creates the standard library's lazily built process-wide objects (the stdout writer) in
/// library memory, once per loaded library. Called by `fmi2Instantiate`.
pub fn create_runtime_buffers() {
    static DONE: Once = Once::new();
    DONE.call_once(|| {
        ACTIVE.store(true, Ordering::Release);
        let _ = std::io::stdout();
        ACTIVE.store(false, Ordering::Release);
    });
}

/// Bytes of the arena in use (for tests).
pub fn arena_bytes_used() -> usize {
    USED.load(Ordering::Relaxed)
}
