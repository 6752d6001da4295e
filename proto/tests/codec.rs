//! The wire format is a contract with every running robot: these tests pin it.

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{BallSeen, OdometryFrame, PoseMsg, VisionFrame};
use dynpush_proto::world::{BallState, RobotState, WorldSnapshot};
use dynpush_proto::{
    decode, encode, DecodeError, Envelope, Expect, Team, MAX_FRAME_BYTES, PROTOCOL_VERSION,
};
use proptest::prelude::*;

fn command() -> Envelope<RobotCommand> {
    Envelope::new(
        Team::A,
        2,
        7,
        1_000_000,
        RobotCommand {
            vx_mps: 1.5,
            vy_mps: -0.25,
            omega_radps: 0.5,
            kick_effort: 0.0,
            handler_on: true,
        },
    )
}

/// Golden bytes: a change here breaks every deployed robot, so it must come with a bump of
/// `PROTOCOL_VERSION`.
#[test]
fn robot_command_golden_bytes() {
    let bytes = encode(&command());
    let expected: Vec<u8> = [
        &[5u8, 0][..],                      // version 5, u16 LE
        &[0, 0, 0, 0],                      // Team::A, variant index u32 LE
        &[2],                               // robot 2
        &[7, 0, 0, 0],                      // seq 7, u32 LE
        &[0x40, 0x42, 0x0f, 0, 0, 0, 0, 0], // stamp 1_000_000 µs, u64 LE
        &1.5f64.to_le_bytes(),
        &(-0.25f64).to_le_bytes(),
        &0.5f64.to_le_bytes(),
        &0.0f64.to_le_bytes(),
        &[1], // handler on
    ]
    .concat();
    assert_eq!(bytes, expected);
}

#[test]
fn roundtrip_all_message_kinds() {
    let c = command();
    assert_eq!(
        decode::<RobotCommand>(&encode(&c), Expect::default()).unwrap(),
        c
    );
    let v = Envelope::new(
        Team::B,
        5,
        1,
        3,
        VisionFrame {
            capture_us: 99,
            self_pose: Some(PoseMsg {
                x_m: 1.0,
                y_m: 2.0,
                heading_rad: 0.3,
            }),
            ball: Some(BallSeen {
                x_m: -1.0,
                y_m: 4.0,
            }),
            obstacles: vec![],
        },
    );
    assert_eq!(
        decode::<VisionFrame>(&encode(&v), Expect::default()).unwrap(),
        v
    );
    let o = Envelope::new(
        Team::A,
        1,
        2,
        3,
        OdometryFrame {
            stamp_us: 4,
            vx_mps: 0.1,
            vy_mps: 0.2,
            omega_radps: 0.3,
            ball_held: false,
        },
    );
    assert_eq!(
        decode::<OdometryFrame>(&encode(&o), Expect::default()).unwrap(),
        o
    );
    let w = Envelope::new(
        Team::A,
        0,
        2,
        3,
        WorldSnapshot {
            ball_holder: None,
            last_touch: None,
            t_us: 5,
            ball: BallState {
                x_m: 0.0,
                y_m: 1.0,
                vx_mps: 2.0,
                vy_mps: 3.0,
            },
            robots: vec![RobotState {
                team: Team::B,
                id: 3,
                x_m: 1.0,
                y_m: 1.0,
                heading_rad: 0.0,
                vx_mps: 0.0,
                vy_mps: 0.0,
                omega_radps: 0.0,
            }],
            obstacles: vec![],
        },
    );
    assert_eq!(
        decode::<WorldSnapshot>(&encode(&w), Expect::default()).unwrap(),
        w
    );
}

#[test]
fn wrong_version_is_rejected_before_decoding() {
    let mut bytes = encode(&command());
    let other = PROTOCOL_VERSION + 1;
    bytes[..2].copy_from_slice(&other.to_le_bytes());
    assert_eq!(
        decode::<RobotCommand>(&bytes, Expect::default()),
        Err(DecodeError::WrongVersion { got: other })
    );
}

#[test]
fn trailing_bytes_are_rejected() {
    let mut bytes = encode(&command());
    bytes.push(0);
    assert_eq!(
        decode::<RobotCommand>(&bytes, Expect::default()),
        Err(DecodeError::TrailingBytes { extra: 1 })
    );
}

#[test]
fn other_team_is_rejected() {
    let bytes = encode(&command());
    let err = decode::<RobotCommand>(
        &bytes,
        Expect {
            team: Some(Team::B),
            ..Expect::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        err,
        DecodeError::WrongTeam {
            got: Team::A,
            expected: Team::B
        }
    );
    assert_eq!(err.kind(), "wrong_team");
}

#[test]
fn oversize_and_truncated_frames_are_rejected() {
    let big = vec![1u8; MAX_FRAME_BYTES + 1];
    assert!(matches!(
        decode::<RobotCommand>(&big, Expect::default()),
        Err(DecodeError::Oversize { .. })
    ));
    assert_eq!(
        decode::<RobotCommand>(&[1], Expect::default()),
        Err(DecodeError::Truncated { len: 1 })
    );
    let bytes = encode(&command());
    let short = &bytes[..bytes.len() - 3];
    assert!(matches!(
        decode::<RobotCommand>(short, Expect::default()),
        Err(DecodeError::Malformed(_))
    ));
}

#[test]
fn a_vision_frame_claiming_a_huge_obstacle_list_is_rejected() {
    // Version, team, robot, seq, stamp, capture, None pose, None ball, then a length of 2^40.
    let mut bytes = PROTOCOL_VERSION.to_le_bytes().to_vec();
    bytes.extend_from_slice(&[0, 0, 0, 0, 1]);
    bytes.extend_from_slice(&[0; 4]);
    bytes.extend_from_slice(&[0; 8]);
    bytes.extend_from_slice(&[0; 8]);
    bytes.extend_from_slice(&[0, 0]);
    bytes.extend_from_slice(&(1u64 << 40).to_le_bytes());
    assert!(matches!(
        decode::<VisionFrame>(&bytes, Expect::default()),
        Err(DecodeError::Malformed(_))
    ));
}

proptest! {
    /// Any bytes at all: decode returns, never panics.
    #[test]
    fn garbage_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let _ = decode::<VisionFrame>(&bytes, Expect::default());
        let _ = decode::<RobotCommand>(&bytes, Expect { team: Some(Team::A), ..Expect::default() });
        let _ = decode::<WorldSnapshot>(&bytes, Expect::default());
    }

    #[test]
    fn commands_roundtrip(vx in -5.0f64..5.0, vy in -5.0f64..5.0, w in -8.0f64..8.0,
                          k in 0.0f64..100.0, h: bool, seq: u32, stamp: u64) {
        let env = Envelope::new(Team::B, 9, seq, stamp, RobotCommand {
            vx_mps: vx, vy_mps: vy, omega_radps: w, kick_effort: k, handler_on: h });
        let back = decode::<RobotCommand>(&encode(&env), Expect { team: Some(Team::B), ..Expect::default() }).unwrap();
        prop_assert_eq!(back, env);
    }
}

/// The fullest share a robot sends in a 5-a-side match, as robot A3 sends it. One datagram
/// of at most 300 bytes with five tracks (issue 11's budget).
fn full_share(tracks: usize) -> Envelope<dynpush_proto::team::TeamShare> {
    let t = 5_000_000;
    Envelope::new(
        Team::A,
        3,
        11,
        t,
        dynpush_proto::team::TeamShare::fullest(t, tracks),
    )
}

#[test]
fn a_share_with_five_obstacle_tracks_fits_in_300_bytes_and_round_trips() {
    let env = full_share(5);
    let bytes = encode(&env);
    assert!(bytes.len() <= 300, "{} bytes", bytes.len());
    let back = decode::<dynpush_proto::team::TeamShare>(&bytes, Expect::default()).unwrap();
    assert_eq!(back, env);
    let o = back.body.obstacles[4];
    assert_eq!(o.pos_m(), [2.0, 3.0]);
    assert_eq!(o.vel_mps(), [0.4, -0.2]);
    assert!((o.sigma_m() - 0.06).abs() < 1e-12);
    assert!((o.radius_m() - 0.25).abs() < 1e-12);
    assert_eq!(o.age_ms, 12);
}

#[test]
fn a_share_with_too_many_or_wild_tracks_is_rejected() {
    use dynpush_proto::team::{ObstacleShare, MAX_SHARED_OBSTACLES};
    let too_many = encode(&full_share(MAX_SHARED_OBSTACLES + 1));
    let err = decode::<dynpush_proto::team::TeamShare>(&too_many, Expect::default()).unwrap_err();
    assert_eq!(err.kind(), "out_of_range", "{err}");
    // Quantising saturates: a track claimed at 1 km sits at the i16 limit, 32.767 m, off the field.
    let mut far = full_share(1);
    far.body.obstacles[0] = ObstacleShare::new([1000.0, 0.0], [0.0, 0.0], 0.1, 0.25, 0.0);
    assert_eq!(far.body.obstacles[0].pos_mm[0], i16::MAX);
    let err =
        decode::<dynpush_proto::team::TeamShare>(&encode(&far), Expect::default()).unwrap_err();
    assert_eq!(err.kind(), "off_field", "{err}");
    let mut nan = full_share(1);
    nan.body.obstacles[0] = ObstacleShare::new([f64::NAN, 0.0], [0.0, 0.0], f64::NAN, 0.25, 0.0);
    assert_eq!(
        nan.body.obstacles[0].pos_mm[0], 0,
        "NaN quantises to 0, never garbage"
    );
    assert_eq!(
        nan.body.obstacles[0].sigma_mm,
        u16::MAX,
        "a NaN σ is the vaguest"
    );
}

/// A team with a key takes only frames sealed with it; everyone else (the recorder, the tap, a
/// team without a key) reads a sealed frame as the plain one.
#[test]
fn sealed_frames_decode_with_their_key_and_for_observers() {
    use dynpush_proto::{seal, TeamKey};
    let ka = TeamKey::from_secret(b"team A: 0123456789abcdef").unwrap();
    let kb = TeamKey::from_secret(b"team B: 0123456789abcdef").unwrap();
    let c = command();
    let plain = encode(&c);
    let sealed = seal(&ka, &plain);
    let with = |k: &TeamKey| Expect::default().with_key(Some(*k));
    assert_eq!(decode::<RobotCommand>(&sealed, with(&ka)).unwrap(), c);
    assert_eq!(
        decode::<RobotCommand>(&sealed, Expect::default()).unwrap(),
        c
    );
    let other = decode::<RobotCommand>(&sealed, with(&kb)).unwrap_err();
    assert_eq!(other.kind(), "other_key");
    assert!(other.to_string().contains(&ka.id_hex()), "{other}");
    assert_eq!(
        decode::<RobotCommand>(&plain, with(&ka))
            .unwrap_err()
            .kind(),
        "untagged"
    );
    // Tampering with the body after sealing.
    let mut bad = sealed.clone();
    let last = bad.len() - 1;
    bad[last] ^= 1;
    assert_eq!(
        decode::<RobotCommand>(&bad, with(&ka)).unwrap_err(),
        DecodeError::BadTag
    );
}
