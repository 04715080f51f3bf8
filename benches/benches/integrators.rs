//! Criterion benchmarks of the integrators on the linear two-mass machine: cost per step (one
//! run of `STEPS` steps, throughput in steps), cost per RHS evaluation (the same run, throughput
//! in acceleration evaluations) and the bare RHS evaluation (the floor under every scheme).
//!
//! `cargo bench -p vibrodyn-benches --bench integrators`
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use vibrodyn_benches::two_mass::{rhs_evals, IntegratorWorkload, TwoMassMachine, SCHEMES, STEPS};

fn workloads() -> Vec<(IntegratorWorkload, u64)> {
    SCHEMES
        .iter()
        .map(|text| {
            let mut w = IntegratorWorkload::new(text).expect("built-in scheme");
            let evals = w.run().expect("the two-mass run succeeds").rhs_evals;
            (w, evals)
        })
        .collect()
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_mass_per_step");
    group.throughput(Throughput::Elements(STEPS));
    for (mut w, _) in workloads() {
        let name = w.name();
        group.bench_function(name, |b| b.iter(|| black_box(w.run().map(|s| s.steps))));
    }
    group.finish();
}

fn per_rhs_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_mass_per_rhs_eval");
    let mut machine = TwoMassMachine::frahm_conveyor();
    group.throughput(Throughput::Elements(STEPS));
    group.bench_function("bare_rhs", |b| {
        b.iter(|| black_box(rhs_evals(&mut machine, STEPS)))
    });
    for (mut w, evals) in workloads() {
        group.throughput(Throughput::Elements(evals));
        let name = w.name();
        group.bench_function(name, |b| b.iter(|| black_box(w.run().map(|s| s.steps))));
    }
    group.finish();
}

criterion_group!(benches, per_step, per_rhs_eval);
criterion_main!(benches);
