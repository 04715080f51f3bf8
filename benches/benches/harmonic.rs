//! Criterion benchmarks of the frequency-response solver: one solve of the Frahm conveyor at its
//! working frequency, the 1901-point sweep (throughput in frequencies) and one solve of random
//! n-DOF chains.
//!
//! `cargo bench -p vibrodyn-benches --bench harmonic`
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use vibrodyn_benches::harmonic::{
    default_frahm_path, load_model, random_chain_model, sweep_omegas, CHAIN_SIZES,
    SOLVE_OMEGA_RAD_S,
};
use vibrodyn_harmonic::HarmonicSolver;

fn conveyor(c: &mut Criterion) {
    let model = load_model(&default_frahm_path()).expect("the example machine loads");
    let solver = HarmonicSolver::new(&model);
    let omegas = sweep_omegas();
    let mut group = c.benchmark_group("harmonic_frahm");
    group.bench_function("solve", |b| {
        b.iter(|| black_box(solver.solve(black_box(SOLVE_OMEGA_RAD_S)).is_ok()))
    });
    group.throughput(Throughput::Elements(omegas.len() as u64));
    group.bench_function("sweep_1901", |b| {
        b.iter(|| black_box(solver.sweep(black_box(&omegas)).map(|r| r.len())))
    });
    group.finish();
}

fn chains(c: &mut Criterion) {
    let mut group = c.benchmark_group("harmonic_chain_solve");
    for n in CHAIN_SIZES {
        let model = random_chain_model(n).expect("valid chain");
        let solver = HarmonicSolver::new(&model);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(solver.solve(black_box(SOLVE_OMEGA_RAD_S)).is_ok()))
        });
    }
    group.finish();
}

criterion_group!(benches, conveyor, chains);
criterion_main!(benches);
