//! Criterion bench of one whole time step of scene S1 "spheres-10k" (10,000 spheres settled in
//! a box of 5 walls; see bench/README.md), on 1 and 2 threads.
//!
//! The scene is built once per thread count from the settled state
//! (/work/shared/bench/data/s1_settled_state.txt.gz, or `S1_STATE`), given the protocol's 200
//! untimed warm-up steps, then `scene.step()` is timed. The bed is at rest, so the scene does not
//! drift measurably over the few thousand steps criterion runs.
//!
//! Run: `cargo bench --bench step` (about 1 minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

#[path = "common/s1.rs"]
mod s1;
use s1::{build, build_with_law, read_state, DEFAULT_STATE};

fn s1_step(c: &mut Criterion) {
    let path = std::env::var("S1_STATE").unwrap_or_else(|_| DEFAULT_STATE.to_string());
    let rows = read_state(&path);
    let mut g = c.benchmark_group("s1_spheres_10k_step");
    for threads in [1usize, 2] {
        sudodem::parallel::set_num_threads(threads).expect("thread count");
        let mut scene = build(&rows);
        scene.run(200).unwrap(); // the protocol's untimed warm-up
        g.bench_function(format!("threads_{threads}"), |b| b.iter(|| black_box(&mut scene).step().unwrap()));
        eprintln!("threads={threads}: after {} steps, {} real contacts", scene.iter, scene.interactions.count_real());
    }
    // The same bed with the Hertz–Mindlin law (issue: at most 1.3× the linear step).
    sudodem::parallel::set_num_threads(1).expect("thread count");
    let mut scene = build_with_law(&rows, true);
    scene.run(200).unwrap();
    g.bench_function("threads_1_hertz_mindlin", |b| b.iter(|| black_box(&mut scene).step().unwrap()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10));
    targets = s1_step
}
criterion_main!(benches);
