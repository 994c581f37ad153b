//! Writes a seeded batch file of DLC runs that differ in the plant only (the batch benchmark of
//! docs/scenarios.md): mass m ~ U[1200, 1700] kg with I_z = 1964·m/1410, `tyre_lky` ~ U[0.7, 1.3].
//!
//! ```text
//! cargo run --release -p master --example make_batch -- RUNS SEED SCENARIO.toml > runs.toml
//! ```

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(runs), Some(seed), Some(scenario)) = (
        args.first().and_then(|s| s.parse::<usize>().ok()),
        args.get(1).and_then(|s| s.parse::<u64>().ok()),
        args.get(2),
    ) else {
        eprintln!("usage: make_batch RUNS SEED SCENARIO.toml > runs.toml");
        std::process::exit(2);
    };
    let scenario = std::fs::canonicalize(scenario).unwrap_or_else(|e| {
        eprintln!("make_batch: {scenario}: {e}");
        std::process::exit(2);
    });
    // splitmix64: a fixed, dependency-free sequence for a given seed
    let mut state = seed;
    let mut uniform = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    };
    println!("# {runs} DLC runs, plant drawn with seed {seed} (master/examples/make_batch.rs)");
    println!("scenario = {:?}", scenario.display().to_string());
    for i in 0..runs {
        let m = uniform(1200.0, 1700.0);
        let lky = uniform(0.7, 1.3);
        println!(
            "\n[[run]]\nname = \"draw-{i}\"\nset = {{ \"plant.m\" = {m:?}, \"plant.Iz\" = {:?}, \"plant.tyre_lky\" = {lky:?} }}",
            1964.0 * m / 1410.0
        );
    }
}
