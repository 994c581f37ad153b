//! FMU state through the exported C ABI: get/set round trip, serialize → free → deserialize
//! into a new instance with bit-identical continuation, serialize buffers, states overwritten,
//! freed, NULL or of another instance, restores out of the error state and from before
//! initialization. Bytes that must be rejected are in `fmu_state_forged.rs`.

mod common;

use common::*;
use fmi2::CoSimModel;
use fmi2::fmu_state::Snapshot;
use std::ffi::c_void;
use std::ptr::{null, null_mut};

#[test]
fn get_set_round_trip_is_bit_identical() {
    let f = running(5);
    let st = f.get_state();
    let before = f.snapshot().unwrap();
    let first = run(&f, 5, 0.01);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.snapshot().unwrap(), before, "everything restored");
    assert_eq!(f.last_successful_time(), 5.0 * 0.01);
    let second = run(&f, 5, 0.01);
    assert_eq!(first, second);
    // The state can be used again.
    assert_eq!(f.set_state(st), OK);
    assert_eq!(run(&f, 5, 0.01), first);
    f.free_state(st);
}

#[test]
fn serialize_free_deserialize_into_a_new_instance_continues_bit_identically() {
    let a = running(7);
    let st = a.get_state();
    let bytes = a.serialize(st);
    a.free_state(st);
    let at_save = a.snapshot().unwrap();
    let reference = run(&a, 20, 0.01);
    a.free();

    let b = Fmu::new("state-new"); // fresh: start values, instantiated
    let (s, st) = b.deserialize(&bytes);
    assert_eq!(s, OK, "{:?}", b.logs());
    assert_eq!(b.set_state(st), OK, "{:?}", b.logs());
    b.free_state(st);
    assert_eq!(b.snapshot().unwrap(), at_save);
    assert_eq!(
        b.get_reals(&[U, K, X0, CALC]),
        (OK, vec![0.3, 1.5, 2.0, 4.0])
    );
    assert_eq!(b.get_strings(&[LABEL]).1[0].as_deref(), Some("serialized"));
    assert_eq!(run(&b, 20, 0.01), reference);
}

#[test]
fn serialized_bytes_are_stable_and_pointer_free() {
    // Two instances in the same state serialize to the same bytes (no addresses inside).
    let a = running(3);
    let b = running(3);
    let (sa, sb) = (a.get_state(), b.get_state());
    assert_eq!(a.serialize(sa), b.serialize(sb));
    // Serializing twice gives the same bytes; the size query agrees.
    assert_eq!(a.serialize(sa), a.serialize(sa));
    let iface = Demo::interface();
    let parsed = Snapshot::from_bytes(&a.serialize(sa), &iface.guid, &iface.info).unwrap();
    assert_eq!(
        parsed.to_bytes(),
        a.serialize(sa),
        "to_bytes ∘ from_bytes = id"
    );
    a.free_state(sa);
    b.free_state(sb);
}

#[test]
fn serialize_buffer_problems_are_errors() {
    let f = running(1);
    let st = f.get_state();
    let n = f.serialize(st).len();
    let mut buf = vec![0u8; n];
    // SAFETY: buffers of the stated sizes (or NULL, which the layer must reject).
    unsafe {
        assert_eq!(
            fmi2SerializeFMUstate(f.c(), st, buf.as_mut_ptr().cast(), n - 1),
            ERROR
        );
        assert!(has(
            &f.logs(),
            log::Level::Error,
            &["fmi2SerializeFMUstate", &format!("{} needed", n)]
        ));
        assert_eq!(fmi2SerializeFMUstate(f.c(), st, null_mut(), n), ERROR);
        assert_eq!(fmi2SerializedFMUstateSize(f.c(), st, null_mut()), ERROR);
        assert_eq!(fmi2SerializedFMUstateSize(f.c(), null_mut(), &mut 0), ERROR);
        assert_eq!(
            fmi2SerializeFMUstate(f.c(), null_mut(), buf.as_mut_ptr().cast(), n),
            ERROR
        );
        // A larger buffer is fine.
        let mut big = vec![0u8; n + 10];
        assert_eq!(
            fmi2SerializeFMUstate(f.c(), st, big.as_mut_ptr().cast(), n + 10),
            OK
        );
        assert_eq!(&big[..n], &f.serialize(st)[..]);
        let mut out: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c(), big.as_ptr().cast(), n, null_mut()),
            ERROR
        );
        assert_eq!(fmi2DeSerializeFMUstate(f.c(), null(), 0, &mut out), ERROR);
        assert_eq!(fmi2DeSerializeFMUstate(f.c(), null(), n, &mut out), ERROR);
        assert!(out.is_null());
    }
    f.free_state(st);
}

#[test]
fn get_fmu_state_into_an_existing_state_overwrites_it() {
    let f = running(2);
    let mut st = f.get_state();
    let first = st;
    run(&f, 3, 0.01);
    let at_five = f.snapshot().unwrap();
    // SAFETY: valid out-pointer holding our state.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c(), &mut st) }, OK);
    assert_eq!(st, first, "the existing state is reused, not leaked");
    run(&f, 3, 0.01);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.snapshot().unwrap(), at_five, "restores the newer content");
    assert_eq!(f.last_successful_time(), 5.0 * 0.01);
    f.free_state(st);
}

#[test]
fn free_fmu_state_sets_null_and_tolerates_null() {
    let f = running(1);
    let mut st = f.get_state();
    // SAFETY: valid pointers to our state / to NULL.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(f.c(), &mut st), OK);
        assert!(st.is_null());
        assert_eq!(
            fmi2FreeFMUstate(f.c(), &mut st),
            OK,
            "freeing a NULL state is a no-op"
        );
        assert_eq!(fmi2FreeFMUstate(f.c(), null_mut()), ERROR);
    }
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2FreeFMUstate", "NULL"]
    ));
}

#[test]
fn null_and_foreign_states_are_rejected() {
    let f = running(1);
    let before = f.snapshot().unwrap();
    // A buffer that is not one of our states (zeros: no magic).
    let mut fake = [0u64; 128];
    let mut p: fmi2FMUstate = fake.as_mut_ptr().cast::<c_void>();
    let mut n = 0usize;
    let mut buf = [0u8; 16];
    // SAFETY: the fake buffer is large and zeroed; the layer must only read its first word.
    unsafe {
        assert_eq!(fmi2SetFMUstate(f.c(), null_mut()), ERROR);
        assert_eq!(fmi2SetFMUstate(f.c(), p), ERROR);
        assert_eq!(fmi2SerializedFMUstateSize(f.c(), p, &mut n), ERROR);
        assert_eq!(
            fmi2SerializeFMUstate(f.c(), p, buf.as_mut_ptr().cast(), 16),
            ERROR
        );
        assert_eq!(fmi2FreeFMUstate(f.c(), &mut p), ERROR);
        assert_eq!(fmi2GetFMUstate(f.c(), null_mut()), ERROR);
    }
    assert!(!p.is_null(), "a foreign pointer is not freed");
    assert!(fake.iter().all(|&w| w == 0), "nor written");
    let errors = f.errors();
    assert_eq!(errors.len(), 6, "{errors:?}");
    assert!(
        errors[1].contains("not a live state of this instance"),
        "{errors:?}"
    );
    assert_eq!(f.snapshot().unwrap(), before);
}

#[test]
fn a_state_restores_out_of_the_error_state() {
    let f = running(4);
    let st = f.get_state();
    let expected = run(&f, 3, 0.01);
    // Drive into error through a failing re-initialization: reset, empty label, init fails.
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_string(LABEL, ""), OK);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(f.step(0.0, 0.01), ERROR, "no steps in the error state");
    assert_eq!(f.set_state(st), OK, "{:?}", f.logs());
    assert_eq!(run(&f, 3, 0.01), expected);
    f.free_state(st);
}

#[test]
fn a_state_from_before_initialization_restores_the_instantiated_state() {
    let f = Fmu::new("state");
    assert_eq!(f.set_real(X0, 9.0), OK);
    let st = f.get_state();
    f.init();
    run(&f, 2, 0.1);
    assert_eq!(f.set_state(st), OK);
    let s = f.snapshot().unwrap();
    assert_eq!(s.machine, fmi2::MachineState::Instantiated);
    assert_eq!(f.step(0.0, 0.1), ERROR, "not initialized any more");
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.real(X), 9.0);
    f.free_state(st);
}

/// FMU states belong to the instance that made them (FMI 2.0: `fmi2SetFMUstate` restores a
/// state this instance copied); another instance refuses the pointer with a message and is
/// unchanged. Moving a state between instances goes through the serialized bytes.
#[test]
fn a_state_pointer_of_another_instance_is_refused_and_its_bytes_restore() {
    let a = running(3);
    let b = Fmu::new("state-b");
    b.init();
    let st = a.get_state();
    let b_before = b.snapshot().unwrap();
    assert_eq!(b.set_state(st), ERROR);
    assert!(
        b.errors()
            .iter()
            .any(|e| e.contains("fmi2SetFMUstate")
                && e.contains("not a live state of this instance")),
        "{:?}",
        b.errors()
    );
    assert_eq!(b.snapshot().unwrap(), b_before);
    let bytes = a.serialize(st);
    let (s, st_b) = b.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(b.set_state(st_b), OK);
    assert_eq!(b.snapshot().unwrap(), a.snapshot().unwrap());
    assert_eq!(run(&a, 4, 0.01), run(&b, 4, 0.01));
    a.free_state(st);
    b.free_state(st_b);
}
