//! What a team key costs a share: encode and decode of the fullest 5v5 share (five obstacle
//! tracks, ≈ 300 bytes) plain, sealed, and decoded with its key.
//! `cargo bench --bench seal`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, encode, seal, Envelope, Expect, Team, TeamKey};

fn share() -> Envelope<TeamShare> {
    let t = 5_000_000;
    Envelope::new(Team::A, 3, 11, t, TeamShare::fullest(t, 5))
}

fn bench(c: &mut Criterion) {
    let key = TeamKey::from_secret(b"a bench's team secret, 32 bytes").unwrap();
    let env = share();
    let plain = encode(&env);
    let sealed = seal(&key, &plain);
    let mut g = c.benchmark_group("share");
    g.throughput(Throughput::Elements(1));
    g.bench_function("encode", |b| b.iter(|| encode(std::hint::black_box(&env))));
    g.bench_function("encode_and_seal", |b| {
        b.iter(|| seal(&key, &encode(std::hint::black_box(&env))))
    });
    g.bench_function("decode_plain", |b| {
        b.iter(|| decode::<TeamShare>(std::hint::black_box(&plain), Expect::default()).unwrap())
    });
    g.bench_function("decode_sealed_with_key", |b| {
        let expect = Expect::default().with_key(Some(key));
        b.iter(|| decode::<TeamShare>(std::hint::black_box(&sealed), expect).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
