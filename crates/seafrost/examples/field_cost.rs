//! What one step of the wave field's CPU twin costs (`seafrost::water::interaction::twin`),
//! for docs/PERFORMANCE.md:
//!
//! ```text
//! cargo run --release -p seafrost --example field_cost
//! ```
//!
//! The default settings (128² cells, the 113-tap kernel) with the island boat's three patches:
//! the row-wise step the renderer and the bodies use against the cell-by-cell form it is
//! tested against. Minimum and median over 5 rounds of 40 steps each, interleaved.

use seafrost::water::interaction::InteractionSettings;
use seafrost::water::interaction::kernel::taps;
use seafrost::water::interaction::twin::{Field, StepParams};
use std::time::Instant;

fn main() {
    let s = InteractionSettings::default();
    let n = s.grid_cells();
    let t = taps(s.taps);
    let pushers = [
        [60.0, 64.0, 1.5, 12.0],
        [62.5, 64.0, 1.5, 12.0],
        [65.0, 64.0, 1.5, 12.0],
    ];
    let p = StepParams::new(&s, t.len(), [1, 0], &pushers);
    let mut f = Field::new(n);
    let (mut fast, mut naive) = (vec![], vec![]);
    for _ in 0..5 {
        let a = Instant::now();
        for _ in 0..40 {
            f.step(&t, &p);
        }
        fast.push(a.elapsed().as_secs_f64() * 1e3 / 40.0);
        let a = Instant::now();
        for _ in 0..40 {
            f.step_naive(&t, &p);
        }
        naive.push(a.elapsed().as_secs_f64() * 1e3 / 40.0);
    }
    let stat = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[0], v[v.len() / 2])
    };
    let (fm, fmed) = stat(&mut fast);
    let (nm, nmed) = stat(&mut naive);
    println!("{n}² cells, {} taps, {} pushers", t.len(), pushers.len());
    println!("row-wise step:     min {fm:.3} ms, median {fmed:.3} ms");
    println!("cell-by-cell step: min {nm:.3} ms, median {nmed:.3} ms");
    println!("ratio (medians): {:.2}×", nmed / fmed);
}
