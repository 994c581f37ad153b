//! The library's interface cell: built once on first use and shared, released at unload
//! (instances keep their copy), built again on the next use.

use fmi2::InterfaceCell;
use model_description::{DefaultExperiment, ModelInfo, Variable};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

static DECLARED: AtomicUsize = AtomicUsize::new(0);

fn declare() -> ModelInfo {
    DECLARED.fetch_add(1, Ordering::SeqCst);
    ModelInfo::from_handles(
        "CellProbe",
        "CellProbe",
        "interface cell test",
        "0.1",
        fmi2::STANDARD_LOG_CATEGORIES.to_vec(),
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            tolerance: 1e-6,
            step_size: 0.1,
        },
        &[0u32, 1],
        |i| match i {
            0 => Variable::input("u", 0.0, "1", "input"),
            _ => Variable::output("y", "1", "output"),
        },
    )
    .expect("valid declaration")
}

// One test, because DECLARED counts over the whole binary.
#[test]
fn built_once_shared_released_and_rebuilt() {
    static CELL: InterfaceCell = InterfaceCell::new();
    assert!(!CELL.is_built());

    // Concurrent first use: one declaration, one interface, shared by every caller.
    let handles: Vec<Arc<fmi2::Interface>> = std::thread::scope(|s| {
        let threads: Vec<_> = (0..8).map(|_| s.spawn(|| CELL.get(declare))).collect();
        threads
            .into_iter()
            .map(|t| t.join().expect("no panic"))
            .collect()
    });
    assert_eq!(DECLARED.load(Ordering::SeqCst), 1);
    assert!(handles.iter().all(|h| Arc::ptr_eq(h, &handles[0])));
    assert!(CELL.is_built());
    let first = Arc::clone(&handles[0]);
    drop(handles);
    assert_eq!(Arc::strong_count(&first), 2, "the cell and this test");

    // Unload: the cell lets go, a live holder (an instance) keeps a valid interface.
    CELL.release();
    assert!(!CELL.is_built());
    assert_eq!(Arc::strong_count(&first), 1);
    assert!(first.xml.contains(&first.guid));

    // Next load: built again, the same GUID (it hashes the declaration).
    let second = CELL.get(declare);
    assert_eq!(DECLARED.load(Ordering::SeqCst), 2);
    assert!(!Arc::ptr_eq(&first, &second));
    assert_eq!(first.guid, second.guid);
    assert_eq!(first.xml, second.xml);
    CELL.release();
    CELL.release(); // releasing an empty cell is harmless
    assert!(!CELL.is_built());
}
