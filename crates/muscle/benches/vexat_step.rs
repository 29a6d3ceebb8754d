//! Placeholder until the vexat model exists: criterion needs at least one function.

use criterion::{Criterion, criterion_group, criterion_main};

fn placeholder(c: &mut Criterion) {
    c.bench_function("vexat_placeholder", |b| {
        b.iter(|| std::hint::black_box(1.0_f64))
    });
}

criterion_group!(benches, placeholder);
criterion_main!(benches);
