//! Reading a scenario from TOML by walking the table with the key path in hand, so every error
//! names the exact key (`robot[1].pose`), and every unknown key is an error.

use toml::{Table, Value};

use super::{ObstacleEntry, RobotEntry, RoleSpec, ScenarioError, ScenarioFile, Spec};
use crate::brain::Role;
use crate::field::Field;
use crate::params::WorldParams;
use crate::profile::Profile;
use dynpush_proto::Team;

const TOP_KEYS: [&str; 10] = [
    "push_target",
    "profiles",
    "name",
    "field",
    "duration_s",
    "seed",
    "ball",
    "robot",
    "obstacle",
    "params",
];
const BALL_KEYS: [&str; 2] = ["pos", "vel"];
const ROBOT_KEYS: [&str; 7] = ["team", "id", "role", "pose", "target", "vel", "speed"];
const OBSTACLE_KEYS: [&str; 4] = ["pos", "vel", "count", "clearance_m"];
const MAX_DURATION_S: f64 = 3600.0;
/// Two full teams and their spares: every robot's frames and the world snapshot stay far below
/// the codec's frame limit (`MAX_FRAME_BYTES`), whatever a file asks for.
pub const MAX_ROBOTS: usize = 24;
/// Fixed or moving opponents standing in for robots; the same bound for the same reason.
pub const MAX_OBSTACLES: usize = 24;
/// Fastest a scenario may set anything moving (ball, obstacle, driven robot): a kicked ball is
/// 8 m/s at most, a robot 2.5 m/s. Matches `proto::plausible::MAX_SPEED_MPS`, so a scenario can
/// never produce a frame its receivers would reject.
const MAX_SPEED_MPS: f64 = dynpush_proto::plausible::MAX_SPEED_MPS;

struct Ctx<'a> {
    file: &'a str,
}

impl Ctx<'_> {
    /// Every value of a `[vx, vy]` (or `[vx, vy, ω]`) within ±`MAX_SPEED_MPS`.
    fn speeds<const N: usize>(&self, spec: &Spec<N>, key: &str) -> Result<(), ScenarioError> {
        for c in spec.extremes() {
            if c.iter().any(|v| v.abs() > MAX_SPEED_MPS) {
                return Err(self.err(
                    key,
                    format!("{c:?}: every component must lie within ±{MAX_SPEED_MPS}"),
                ));
            }
        }
        Ok(())
    }

    fn err(&self, key: impl Into<String>, msg: impl Into<String>) -> ScenarioError {
        ScenarioError::new(self.file, key, msg)
    }

    fn only_keys(&self, t: &Table, allowed: &[&str], path: &str) -> Result<(), ScenarioError> {
        for k in t.keys() {
            if !allowed.contains(&k.as_str()) {
                let key = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                return Err(self.err(
                    key,
                    format!("unknown key (expected one of: {})", allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }

    fn number(&self, v: &Value, key: &str) -> Result<f64, ScenarioError> {
        let x = match v {
            Value::Float(f) => *f,
            Value::Integer(i) => *i as f64,
            other => {
                return Err(self.err(
                    key,
                    format!("expected a number, found {}", other.type_str()),
                ))
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(key, "must be a finite number"))
        }
    }

    fn array<const N: usize>(&self, v: &Value, key: &str) -> Result<[f64; N], ScenarioError> {
        let Value::Array(a) = v else {
            return Err(self.err(
                key,
                format!("expected an array of {N} numbers, found {}", v.type_str()),
            ));
        };
        if a.len() != N {
            return Err(self.err(key, format!("expected {N} numbers, found {}", a.len())));
        }
        let mut out = [0.0; N];
        for (i, x) in a.iter().enumerate() {
            out[i] = self.number(x, &format!("{key}[{i}]"))?;
        }
        Ok(out)
    }

    /// `{ min = …, max = … }` with each side read by `one` and `ordered(min, max)` checked;
    /// `None` when `v` is not a table (a single value, for the caller to read).
    fn min_max<T>(
        &self,
        v: &Value,
        key: &str,
        one: impl Fn(&Value, &str) -> Result<T, ScenarioError>,
        ordered: impl Fn(&T, &T) -> bool,
    ) -> Result<Option<(T, T)>, ScenarioError> {
        let Value::Table(t) = v else {
            return Ok(None);
        };
        self.only_keys(t, &["min", "max"], key)?;
        let get = |k: &str| {
            t.get(k).ok_or_else(|| {
                self.err(format!("{key}.{k}"), "missing (a range needs min and max)")
            })
        };
        let min = one(get("min")?, &format!("{key}.min"))?;
        let max = one(get("max")?, &format!("{key}.max"))?;
        if !ordered(&min, &max) {
            return Err(self.err(key, "min must not exceed max"));
        }
        Ok(Some((min, max)))
    }

    /// `[a, b, …]` or `{ min = [...], max = [...] }`.
    fn spec<const N: usize>(&self, v: &Value, key: &str) -> Result<Spec<N>, ScenarioError> {
        let range = self.min_max(
            v,
            key,
            |x, k| self.array::<N>(x, k),
            |min, max| min.iter().zip(max).all(|(a, b)| a <= b),
        )?;
        match range {
            Some((min, max)) => Ok(Spec::Range { min, max }),
            None => Ok(Spec::Fixed(self.array::<N>(v, key)?)),
        }
    }

    /// A single number, or a `{ min, max }` range of one.
    fn scalar_spec(&self, v: &Value, key: &str) -> Result<Spec<1>, ScenarioError> {
        match self.min_max(v, key, |x, k| self.number(x, k), |a, b| a <= b)? {
            Some((min, max)) => Ok(Spec::Range {
                min: [min],
                max: [max],
            }),
            None => Ok(Spec::Fixed([self.number(v, key)?])),
        }
    }

    /// A count: `2`, or `{ min = 0, max = 3 }` drawn per run.
    fn count(&self, v: &Value, key: &str) -> Result<(u32, u32), ScenarioError> {
        let int = |v: &Value, key: &str| match v {
            Value::Integer(i) if (0..=MAX_OBSTACLES as i64).contains(i) => Ok(*i as u32),
            other => Err(self.err(
                key,
                format!("expected an integer 0..={MAX_OBSTACLES}, found {other}"),
            )),
        };
        match self.min_max(v, key, int, |a, b| a <= b)? {
            Some(range) => Ok(range),
            None => {
                let n = int(v, key)?;
                Ok((n, n))
            }
        }
    }

    fn string<'v>(&self, v: &'v Value, key: &str) -> Result<&'v str, ScenarioError> {
        v.as_str()
            .ok_or_else(|| self.err(key, format!("expected a string, found {}", v.type_str())))
    }

    fn tables<'v>(&self, v: Option<&'v Value>, key: &str) -> Result<Vec<&'v Table>, ScenarioError> {
        match v {
            None => Ok(vec![]),
            Some(Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    x.as_table().ok_or_else(|| {
                        self.err(format!("{key}[{i}]"), "expected a table ([[...]])")
                    })
                })
                .collect(),
            Some(other) => Err(self.err(
                key,
                format!(
                    "expected an array of tables ([[{key}]]), found {}",
                    other.type_str()
                ),
            )),
        }
    }
}

pub(super) fn parse(file: &str, text: &str) -> Result<ScenarioFile, ScenarioError> {
    let cx = Ctx { file };
    let top: Table = text.parse::<Table>().map_err(|e| {
        let at = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                let line = before.matches('\n').count() + 1;
                let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                format!("line {line}, column {col}")
            })
            .unwrap_or_default();
        cx.err(at, format!("invalid TOML: {}", e.message()))
    })?;
    cx.only_keys(&top, &TOP_KEYS, "")?;

    let name = match top.get("name") {
        Some(v) => cx.string(v, "name")?.to_string(),
        None => std::path::Path::new(file).file_stem().map_or_else(
            || "scenario".to_string(),
            |s| s.to_string_lossy().into_owned(),
        ),
    };
    let field = match top.get("field") {
        Some(v) => {
            let n = cx.string(v, "field")?;
            Field::by_name(n).ok_or_else(|| {
                cx.err(
                    "field",
                    format!(
                        "unknown field `{n}` (expected one of: {})",
                        Field::NAMES.join(", ")
                    ),
                )
            })?
        }
        None => Field::MSL2014,
    };
    let duration_s = match top.get("duration_s") {
        Some(v) => cx.number(v, "duration_s")?,
        None => {
            return Err(cx.err(
                "duration_s",
                "missing (how long the scenario runs, seconds)",
            ))
        }
    };
    if !(duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
        return Err(cx.err(
            "duration_s",
            format!("must lie in (0, {MAX_DURATION_S}], got {duration_s}"),
        ));
    }
    let seed = match top.get("seed") {
        Some(Value::Integer(i)) if *i >= 0 => *i as u64,
        Some(v) => {
            return Err(cx.err(
                "seed",
                format!("expected a non-negative integer, found {v}"),
            ))
        }
        None => 0,
    };

    let params = match top.get("params") {
        None => WorldParams::default(),
        Some(v @ Value::Table(_)) => {
            let de = v.clone();
            let p: WorldParams = serde_path_to_error::deserialize(de).map_err(|e| {
                let path = e.path().to_string();
                let key = if path == "." {
                    "params".to_string()
                } else {
                    format!("params.{path}")
                };
                cx.err(key, e.into_inner().message().to_string())
            })?;
            p.validate().map_err(|e| cx.err(e.key, e.reason))?;
            p
        }
        Some(other) => {
            return Err(cx.err(
                "params",
                format!("expected a table, found {}", other.type_str()),
            ))
        }
    };

    let profiles = profiles(&cx, top.get("profiles"), &params)?;

    let (ball_pos, ball_vel) = match top.get("ball") {
        None => (Spec::Fixed([0.0, 0.0]), Spec::Fixed([0.0, 0.0])),
        Some(Value::Table(b)) => {
            cx.only_keys(b, &BALL_KEYS, "ball")?;
            let pos = b
                .get("pos")
                .map(|v| cx.spec::<2>(v, "ball.pos"))
                .transpose()?
                .unwrap_or(Spec::Fixed([0.0; 2]));
            let vel = b
                .get("vel")
                .map(|v| cx.spec::<2>(v, "ball.vel"))
                .transpose()?
                .unwrap_or(Spec::Fixed([0.0; 2]));
            cx.speeds(&vel, "ball.vel")?;
            (pos, vel)
        }
        Some(other) => {
            return Err(cx.err(
                "ball",
                format!("expected a table, found {}", other.type_str()),
            ))
        }
    };
    for corner in ball_pos.extremes() {
        if !field.on_floor(crate::geom::Vec2::new(corner[0], corner[1])) {
            return Err(cx.err(
                "ball.pos",
                format!("{corner:?} is outside the {} floor", field.name),
            ));
        }
    }

    let mut robots = Vec::new();
    for (i, t) in cx
        .tables(top.get("robot"), "robot")?
        .into_iter()
        .enumerate()
    {
        if i >= MAX_ROBOTS {
            return Err(cx.err("robot", format!("more than {MAX_ROBOTS} robots")));
        }
        robots.push(robot(&cx, t, &format!("robot[{i}]"), &field)?);
    }
    for (i, a) in robots.iter().enumerate() {
        if robots[..i]
            .iter()
            .any(|b: &RobotEntry| b.team == a.team && b.id == a.id)
        {
            return Err(cx.err(
                format!("robot[{i}].id"),
                format!("robot {}{} appears twice", a.team, a.id),
            ));
        }
    }

    let mut obstacles = Vec::new();
    let mut most = 0u32;
    for (i, t) in cx
        .tables(top.get("obstacle"), "obstacle")?
        .into_iter()
        .enumerate()
    {
        let path = format!("obstacle[{i}]");
        cx.only_keys(t, &OBSTACLE_KEYS, &path)?;
        let pos = match t.get("pos") {
            Some(v) => cx.spec::<2>(v, &format!("{path}.pos"))?,
            None => return Err(cx.err(format!("{path}.pos"), "missing")),
        };
        for c in pos.extremes() {
            if !field.on_floor(crate::geom::Vec2::new(c[0], c[1])) {
                return Err(cx.err(
                    format!("{path}.pos"),
                    format!("{c:?} is outside the {} floor", field.name),
                ));
            }
        }
        let vel = t
            .get("vel")
            .map(|v| cx.spec::<2>(v, &format!("{path}.vel")))
            .transpose()?
            .unwrap_or(Spec::Fixed([0.0; 2]));
        cx.speeds(&vel, &format!("{path}.vel"))?;
        let count = match t.get("count") {
            None => (1, 1),
            Some(v) => cx.count(v, &format!("{path}.count"))?,
        };
        most += count.1;
        if most as usize > MAX_OBSTACLES {
            return Err(cx.err(
                format!("{path}.count"),
                format!("more than {MAX_OBSTACLES} obstacles in all"),
            ));
        }
        let clearance_m = match t.get("clearance_m") {
            None => 0.0,
            Some(v) => {
                let c = cx.number(v, &format!("{path}.clearance_m"))?;
                if !(0.0..=5.0).contains(&c) {
                    return Err(cx.err(
                        format!("{path}.clearance_m"),
                        format!("must lie in [0, 5] m, got {c}"),
                    ));
                }
                c
            }
        };
        obstacles.push(ObstacleEntry {
            pos,
            vel,
            count,
            clearance_m,
        });
    }

    let push_target = top
        .get("push_target")
        .map(|v| cx.spec::<2>(v, "push_target"))
        .transpose()?;
    if let Some(t) = &push_target {
        for c in t.extremes() {
            if !field.on_floor(crate::geom::Vec2::new(c[0], c[1])) {
                return Err(cx.err(
                    "push_target",
                    format!("{c:?} is outside the {} floor", field.name),
                ));
            }
        }
    }
    let mains = robots
        .iter()
        .filter(|r| r.role == RoleSpec::AttackerMain)
        .count();
    let assists = robots
        .iter()
        .filter(|r| r.role == RoleSpec::AttackerAssist)
        .count();
    if mains > 1 || assists > 1 {
        return Err(cx.err(
            "robot",
            "at most one attacker_main and one attacker_assist per scenario",
        ));
    }
    if mains == 1 && assists == 0 {
        return Err(cx.err(
            "robot",
            "an attacker_main needs an attacker_assist to pass to",
        ));
    }

    Ok(ScenarioFile {
        source: file.to_string(),
        name,
        field,
        duration_s,
        seed,
        ball_pos,
        ball_vel,
        robots,
        obstacles,
        params,
        profiles,
        push_target,
    })
}

/// `[profiles] A = "falcons-2022"`: each team's robot profile (`crate::profile`), checked
/// over the scenario's own `[params]`.
fn profiles(
    cx: &Ctx,
    v: Option<&Value>,
    params: &WorldParams,
) -> Result<[Option<Profile>; 2], ScenarioError> {
    let mut out = [None, None];
    let Some(v) = v else {
        return Ok(out);
    };
    let Value::Table(t) = v else {
        return Err(cx.err(
            "profiles",
            format!("expected a table, found {}", v.type_str()),
        ));
    };
    cx.only_keys(t, &["A", "B"], "profiles")?;
    for (k, name) in t {
        let key = format!("profiles.{k}");
        let p = Profile::parse(cx.string(name, &key)?).map_err(|e| cx.err(&key, e))?;
        p.apply(params).map_err(|e| cx.err(&key, e.reason))?;
        out[usize::from(k == "B")] = Some(p);
    }
    Ok(out)
}

fn robot(cx: &Ctx, t: &Table, path: &str, field: &Field) -> Result<RobotEntry, ScenarioError> {
    cx.only_keys(t, &ROBOT_KEYS, path)?;
    let key = |k: &str| format!("{path}.{k}");
    let need = |k: &str| t.get(k).ok_or_else(|| cx.err(key(k), "missing"));
    let team_s = cx.string(need("team")?, &key("team"))?;
    let team = Team::parse(team_s).ok_or_else(|| {
        cx.err(
            key("team"),
            format!("unknown team `{team_s}` (expected A or B)"),
        )
    })?;
    let id = match need("id")? {
        Value::Integer(i) if (0..=255).contains(i) => *i as u8,
        v => return Err(cx.err(key("id"), format!("expected an integer 0..=255, found {v}"))),
    };
    let pose = cx.spec::<3>(need("pose")?, &key("pose"))?;
    for c in pose.extremes() {
        if !field.on_floor(crate::geom::Vec2::new(c[0], c[1])) {
            return Err(cx.err(
                key("pose"),
                format!(
                    "robot at ({}, {}) is outside the {} field and its run-off",
                    c[0], c[1], field.name
                ),
            ));
        }
    }
    let role_s = match t.get("role") {
        Some(v) => cx.string(v, &key("role"))?,
        None => "idle",
    };
    // Which keys each role takes beyond team/id/role/pose.
    let (role, uses): (RoleSpec, &[&str]) = match role_s {
        "idle" => (RoleSpec::Idle, &[]),
        "attacker_main" => (RoleSpec::AttackerMain, &[]),
        "attacker_assist" => (RoleSpec::AttackerAssist, &[]),
        "team" => (RoleSpec::Team, &[]),
        "goto" => (
            RoleSpec::Goto {
                target: cx.spec::<3>(need("target")?, &key("target"))?,
            },
            &["target"],
        ),
        "drive" => {
            let vel = cx.spec::<3>(need("vel")?, &key("vel"))?;
            cx.speeds(&vel, &key("vel"))?;
            (RoleSpec::Drive { vel }, &["vel"])
        }
        "kick" => {
            let target = cx.spec::<2>(need("target")?, &key("target"))?;
            let speed = cx.scalar_spec(need("speed")?, &key("speed"))?;
            for s in speed.extremes() {
                if !(s[0] > 0.0 && s[0] <= 12.0) {
                    return Err(cx.err(
                        key("speed"),
                        format!("kick speed must lie in (0, 12] m/s, got {}", s[0]),
                    ));
                }
            }
            (
                RoleSpec::Kick {
                    target,
                    speed_mps: speed,
                },
                &["target", "speed"],
            )
        }
        other => {
            return Err(cx.err(
                key("role"),
                format!(
                    "unknown role `{other}` (expected one of: {})",
                    <Role as strum::VariantNames>::VARIANTS.join(", ")
                ),
            ))
        }
    };
    for k in ["target", "vel", "speed"] {
        if t.contains_key(k) && !uses.contains(&k) {
            return Err(cx.err(key(k), format!("does not apply to role `{role_s}`")));
        }
    }
    Ok(RobotEntry {
        team,
        id,
        role,
        pose,
    })
}
