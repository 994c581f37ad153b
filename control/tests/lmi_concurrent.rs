//! Syntheses on several threads at once (an importer initialising controller instances on a
//! thread pool) give bit for bit the results of the same syntheses run one after the other.
//! The statically linked serial OpenBLAS is not safe for concurrent callers; `lmi::blas`
//! serialises the solves.

use control::ControllerParams;
use control::design::{self, DesignOptions};

/// γ*, γ and the gains of the FMU's design of `controller` (1 or 2), as bits.
fn fingerprint(controller: i32) -> Vec<u64> {
    let p = ControllerParams {
        controller,
        ..ControllerParams::default()
    };
    let r = design::synthesis(&p, &DesignOptions::default())
        .expect("the FMU's designs synthesise")
        .expect("controllers 1 and 2 have LMI gains");
    let mut bits = vec![r.gamma_star.to_bits(), r.gamma.to_bits()];
    bits.extend(r.gains.k.iter().flatten().map(|k| k.to_bits()));
    bits
}

#[test]
fn concurrent_syntheses_equal_sequential_ones() {
    let designs = [1, 2];
    let sequential: Vec<Vec<u64>> = designs.iter().map(|&c| fingerprint(c)).collect();
    let concurrent: Vec<(usize, Vec<u64>)> = std::thread::scope(|s| {
        let threads: Vec<_> = (0..4)
            .map(|i| {
                let c = designs[i % 2];
                s.spawn(move || (i % 2, fingerprint(c)))
            })
            .collect();
        threads
            .into_iter()
            .map(|t| t.join().expect("no panic"))
            .collect()
    });
    for (which, bits) in concurrent {
        assert_eq!(bits, sequential[which], "design {which} on a thread");
    }
}
