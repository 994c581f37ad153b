//! Syntheses on several threads at once (an importer initialising controller instances on a
//! thread pool) give bit for bit the results of the same syntheses run one after the other.
//! The statically linked serial OpenBLAS is not safe for concurrent callers; `lmi::blas`
//! serialises the solves.

use control::lmi::{DesignModel, SynthesisOptions, synthesize};

/// γ*, γ and the gains as bits.
fn fingerprint(model: &DesignModel) -> Vec<u64> {
    let r = synthesize(model, &SynthesisOptions::default()).expect("the FMU's designs synthesise");
    let mut bits = vec![r.gamma_star.to_bits(), r.gamma.to_bits()];
    bits.extend(r.gains.k.iter().flatten().map(|k| k.to_bits()));
    bits
}

#[test]
fn concurrent_syntheses_equal_sequential_ones() {
    let designs = [DesignModel::default(), DesignModel::controller2()];
    let sequential: Vec<Vec<u64>> = designs.iter().map(fingerprint).collect();
    let concurrent: Vec<(usize, Vec<u64>)> = std::thread::scope(|s| {
        let threads: Vec<_> = (0..4)
            .map(|i| {
                let d = &designs[i % 2];
                s.spawn(move || (i % 2, fingerprint(d)))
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
