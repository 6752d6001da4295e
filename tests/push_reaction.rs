//! The defence's answer to each push is measured in a game: for every push made, the other
//! side's keeper and nearest defender, where they stood at the touch (the same place the touch
//! itself records) and when their targets moved, they reached the path and the ball got there.

mod common;

#[test]
fn every_push_made_records_how_the_keeper_and_a_defender_answered() {
    let eval = common::stdout_json(
        common::bin()
            .args(["eval", "--json", "--matches", "4", "--half-s", "60"])
            .args(["--planner-b", "nopush", "--match"])
            .arg(common::scenario("match-5v5.toml")),
    );
    let touches: Vec<&serde_json::Value> = eval["games"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|g| g["figures"].as_array().unwrap())
        .flat_map(|f| f["push_touches"].as_array().unwrap())
        .collect();
    assert!(!touches.is_empty(), "these four games have a push made");
    for t in touches {
        let k = &t["keeper_reaction"];
        assert!(k.is_object(), "a keeper answers every push: {t}");
        let close = |a: &serde_json::Value, b: &serde_json::Value| {
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9
        };
        assert!(close(&k["along_m"], &t["keeper_along_m"]), "{t}");
        assert!(close(&k["beside_m"], &t["keeper_beside_m"]), "{t}");
        for r in [k, &t["defender_reaction"]] {
            if r.is_null() {
                continue;
            }
            for key in ["target_moved_s", "reached_s", "ball_there_s"] {
                if let Some(s) = r[key].as_f64() {
                    assert!((0.0..=3.0).contains(&s), "{key} within the watch: {t}");
                }
            }
        }
    }
    // The summary counts what the touches hold.
    let s = &eval["a"]["keeper_reaction"];
    assert!(s["pushes"].as_u64().unwrap() >= 1, "{s}");
    assert!(s["moved"].as_u64() <= s["pushes"].as_u64());
}
