//! World steps/s and the lockstep (world + sensors + 2 brains) steps/s.
//! `cargo bench --bench world`; `dynpush bench` prints the same figures as a report.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use dynpush::scenario::ScenarioFile;
use dynpush::sim::{build_world, Lockstep};

const SCENARIO: &str = r#"
duration_s = 30.0
seed = 1
[ball]
pos = [0.0, -2.0]
vel = [1.0, 3.0]
[[robot]]
team = "A"
id = 1
role = "kick"
pose = [0.0, -3.0, 1.5708]
target = [3.0, 3.0]
speed = 4.0
[[robot]]
team = "A"
id = 2
role = "goto"
pose = [-3.0, 0.0, 0.0]
target = [3.0, 2.0, 1.5708]
[[obstacle]]
pos = [1.0, 1.0]
"#;

fn bench(c: &mut Criterion) {
    let scn = ScenarioFile::parse("bench", SCENARIO).unwrap().resolve(1);
    let mut g = c.benchmark_group("two_robots");
    g.throughput(Throughput::Elements(1000));
    g.bench_function("world_1000_steps", |b| {
        let mut w = build_world(&scn);
        b.iter(|| {
            for _ in 0..1000 {
                std::hint::black_box(w.step());
            }
        })
    });
    g.bench_function("lockstep_1000_steps", |b| {
        let mut ls = Lockstep::new(&scn);
        b.iter(|| {
            for _ in 0..1000 {
                std::hint::black_box(ls.step().len());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
