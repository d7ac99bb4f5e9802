//! Criterion benchmark of one engine cycle on a dropped pile of random ~24-corner polyhedra
//! (issue 3 point 9). `cargo bench --bench engine`; `bloks3d bench` prints the full report
//! (particle-steps/s, time split, memory) on the 2,000-block pile.
#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use bloks3d::engine::scenario::{PileSpec, dropped_pile};
use criterion::{Criterion, criterion_group, criterion_main};

fn step_pile(c: &mut Criterion) {
    let mut w = dropped_pile(&PileSpec {
        blocks: 300,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.05,
        drop_speed: 0.2,
        gldgrt: 0.02,
        ..PileSpec::default()
    })
    .expect("pile");
    w.begin_run();
    w.run(3000, |_| true).expect("settle");
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        let mut wt = w.clone();
        wt.refresh_derived();
        c.bench_function(&format!("cycle, 300-block pile, {threads} threads"), |b| {
            b.iter(|| pool.install(|| wt.step().expect("step")))
        });
    }
}

criterion_group!(benches, step_pile);
criterion_main!(benches);
