//! What a team key costs a share: encode and decode of the fullest 5v5 share (five obstacle
//! tracks, ≈ 300 bytes) plain, sealed, and decoded with its key.
//! `cargo bench --bench seal`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use dynpush::proto::team::{BallShare, KickShare, ObstacleShare, PushShare, RoleTag, TeamShare};
use dynpush::proto::{decode, encode, seal, Envelope, Expect, Team, TeamKey};

fn share() -> Envelope<TeamShare> {
    let t = 5_000_000;
    Envelope::new(
        Team::A,
        3,
        11,
        t,
        TeamShare {
            t_us: t,
            pose: [1.0, -2.0, 0.5],
            vel: [0.3, 0.1],
            ball: Some(BallShare {
                pos: [0.5, 1.5],
                vel: [0.0, 2.0],
                pos_sigma_m: 0.05,
                vel_sigma_mps: 0.1,
                decel_mps2: 0.6,
                held: false,
            }),
            role: RoleTag::AttackerMain,
            push: PushShare {
                intercept: Some([2.0, 6.0]),
                arrival_speed_mps: 2.5,
                kick: Some(KickShare {
                    t_us: t,
                    from: [0.0, 0.0],
                    vel: [1.0, 4.0],
                }),
                ..PushShare::new(5, 1, [0.0, 9.0])
            },
            obstacles: (0..5)
                .map(|k| ObstacleShare::new([k as f64 - 2.0, 3.0], [0.4, -0.2], 0.06, 0.25, 0.012))
                .collect(),
        },
    )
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
