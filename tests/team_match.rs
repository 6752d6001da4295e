//! Whole refereed 5v5 games in lockstep (issue 12): the team play of every robot, the automatic
//! referee through the MSL game states, the sim placing the ball for each restart.

use dynpush::lab::{flow, play_game, GameOptions, GameReport};
use dynpush::scenario::ScenarioFile;

fn game(half_s: f64, seed: u64) -> GameReport {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/scenarios/match-5v5.toml");
    let file = ScenarioFile::load(&p).unwrap();
    play_game(
        &file.resolve(seed),
        &GameOptions {
            half_s,
            teams: Default::default(),
            faults: Default::default(),
        },
    )
}

#[test]
fn a_whole_game_runs_through_both_halves_with_every_role_played() {
    let r = game(20.0, 1);
    assert!(r.ended, "the game did not reach END_GAME: {:?}", r.commands);
    assert_eq!(
        flow(&r),
        ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"]
    );
    assert_eq!(r.rejected, 0, "the game state machine refused a command");
    // The score is the referee's GOAL commands.
    for (k, team) in ["A", "B"].iter().enumerate() {
        let goals = r
            .commands
            .iter()
            .filter(|c| {
                c.command == "GOAL" && c.team.map(|t| t.to_string()).as_deref() == Some(team)
            })
            .count() as u32;
        assert_eq!(r.score[k], goals, "{team}");
    }
    // Robot 1 keeps goal all game; the others change roles as the ball moves.
    for robot in &r.robots {
        let share: f64 = robot.roles.values().sum();
        assert!((share - 1.0).abs() < 1e-6, "{robot:?}");
        if robot.name.ends_with('1') {
            assert_eq!(robot.roles.get("keeper"), Some(&1.0), "{robot:?}");
        } else {
            assert!(!robot.roles.contains_key("keeper"), "{robot:?}");
        }
    }
    for side in ["A", "B"] {
        let roles: std::collections::BTreeSet<&str> = r
            .robots
            .iter()
            .filter(|x| x.name.starts_with(side))
            .flat_map(|x| x.roles.keys().map(String::as_str))
            .collect();
        assert_eq!(roles.len(), 5, "team {side} played {roles:?}");
    }
    // The ball is played: kicks, and restarts given to both sides.
    let kicks: u32 = r
        .figures
        .iter()
        .map(|f| f.shots + f.passes_tried + f.pushes_tried)
        .sum();
    assert!(kicks > 0, "{:?}", r.figures);
    // Every push tried has exactly one fate, and every push made (its pass met) its touch.
    for f in &r.figures {
        assert_eq!(f.push_fates.values().sum::<u32>(), f.pushes_tried, "{f:?}");
        let made: u32 = ["scored", "saved", "blocked", "pushed_out", "pushed_lost"]
            .iter()
            .filter_map(|k| f.push_fates.get(*k))
            .sum();
        assert_eq!(f.push_touches.len() as u32, made, "{f:?}");
        for t in &f.push_touches {
            let fate = t.fate.expect("a touch reported has its fate");
            assert!(f.push_fates.contains_key(fate.name()), "{t:?}");
            assert!(t.after_pass_s > 0.0 && t.pushed_mps > 0.0, "{t:?}");
        }
    }
    // The team agrees on its ball player nearly always, though every robot decides alone: in
    // 40 games of 2 × 60 s a team is in conflict 1.2 % of play at the median, 2.1 % at worst.
    for f in &r.figures {
        assert!(
            f.conflict_s < 0.03 * r.running_s,
            "{f:?} in {} s of play",
            r.running_s
        );
    }
}

#[test]
fn the_same_seed_plays_the_same_game() {
    let a = game(8.0, 7);
    let b = game(8.0, 7);
    assert_eq!(a.commands, b.commands);
    assert_eq!(a.score, b.score);
    assert_eq!(a.figures, b.figures);
    assert_eq!(a.robots, b.robots);
}

#[test]
fn a_pairing_swaps_sides_every_other_game_and_counts_by_setup() {
    use dynpush::config::TeamSetup;
    use dynpush::lab::{run_indices, summarize, LabReport, RunKind, RunSpec, Timing};
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/scenarios/match-5v5.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    let nopush = TeamSetup::parse("nopush").unwrap();
    let dynpush = TeamSetup::default();
    let spec = RunSpec {
        kind: RunKind::Match {
            matches: 2,
            half_s: 10.0,
            teams: [dynpush, nopush],
        },
        source: p.display().to_string(),
        scenario_text: text,
        seed: 5,
        loss: 0.0,
        delay_us: 0,
        jitter_us: 0,
        burst: 0.0,
        version: "test".into(),
        cell: None,
        hardware: Vec::new(),
        profiles: [None, None],
    };
    let file = spec.file().unwrap();
    let mut records = Vec::new();
    run_indices(&spec, &file, &[0, 1], 2, false, |r| records.push(r));
    let LabReport::Match(r) = summarize(
        &spec,
        records,
        Timing {
            wall_s: 1.0,
            threads: 2,
        },
    ) else {
        panic!("a match run's report")
    };
    assert_eq!(r.games[0].teams, [dynpush, nopush]);
    assert_eq!(
        r.games[1].teams,
        [nopush, dynpush],
        "game 1 swaps the setups"
    );
    assert_eq!(
        (r.a.setup.as_str(), r.b.setup.as_str()),
        ("dynpush", "nopush")
    );
    let g = &r.games;
    assert_eq!(r.a.goals, g[0].score[0] + g[1].score[1]);
    assert_eq!(r.b.goals, g[0].score[1] + g[1].score[0]);
    let pushes = g[0].figures[0].pushes_tried + g[1].figures[1].pushes_tried;
    assert_eq!(r.a.pushes_tried, pushes);
    assert_eq!(r.b.pushes_tried, 0, "nopush never pushes, on either side");
    assert_eq!(r.a.push_fates.values().sum::<u32>(), r.a.pushes_tried);
    assert!(r.b.push_fates.is_empty());
    let diff = |a: u32, b: u32| f64::from(a) - f64::from(b);
    let mean = (diff(g[0].score[0], g[0].score[1]) + diff(g[1].score[1], g[1].score[0])) / 2.0;
    assert_eq!(r.goal_difference, mean);
}

#[test]
fn a_push_made_in_a_game_carries_the_world_at_its_touch() {
    // A seed whose first half has a push made (found with `dynpush eval --half-s 40`).
    let r = game(40.0, 9_705_127_710_963_837_000);
    let touches: Vec<_> = r.figures.iter().flat_map(|f| &f.push_touches).collect();
    assert!(!touches.is_empty(), "no push made: {:?}", r.figures);
    for t in touches {
        // Pushed toward the goal it attacks, from within the push's reach of its line, the
        // other side's keeper seen.
        assert!(t.pushed_mps > 1.0, "{t:?}");
        let to_line = t.to_line_m.expect("a push heads for the goal line");
        assert!(to_line > 0.5 && to_line < 8.0, "{t:?}");
        assert!(t.line_x_m.is_some_and(|x| x.abs() < 3.0), "{t:?}");
        assert!(
            t.keeper_along_m.is_some() && t.keeper_beside_m.is_some(),
            "{t:?}"
        );
        assert!(t.fate.is_some(), "{t:?}");
    }
}
