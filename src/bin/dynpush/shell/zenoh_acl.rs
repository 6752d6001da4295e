//! Zenoh's own access control for a deployment: one router that every process reaches as a
//! client with a user name and password of its own (zenoh's `usrpwd` authentication), and an
//! access-control list on that router, default deny, that lets each process publish only its
//! own keys. A robot may put only its own shares, plans, traces and commands and hold only its
//! own liveliness token; only a team's base station puts that team's referee frames; only the
//! sim puts sensor frames and the world; only the RefBox emulator places the ball. Anyone
//! authenticated may subscribe, query and list (reading is not what a stranger could abuse);
//! anyone else does not get a session at all.
//!
//! The rules are checked where the message enters the router (`ingress`): a put a process has no
//! right to is dropped there and reaches nobody. Everything the router sends on (`egress`) is
//! allowed, since it only ever sends on what some ingress rule let in.
//!
//! This file only builds the configs (plain JSON); `dynpush acl` writes them, `dynpush router`
//! runs the router, `dynpush match --zenoh-acl` does both for a match.

use std::io::Write;
use std::os::unix::fs::{DirBuilderExt, OpenOptionsExt};
use std::path::{Path, PathBuf};

use dynpush::proto::{keys, RobotId, Team};
use serde_json::{json, Value};

/// Every kind of message zenoh's ACL knows; the router forwards them all (egress).
const ALL_MESSAGES: [&str; 9] = [
    "put",
    "delete",
    "declare_subscriber",
    "query",
    "declare_queryable",
    "reply",
    "liveliness_token",
    "declare_liveliness_subscriber",
    "liveliness_query",
];

/// What everyone authenticated may send the router: subscribing, querying, listing tokens.
const READ_MESSAGES: [&str; 4] = [
    "declare_subscriber",
    "query",
    "declare_liveliness_subscriber",
    "liveliness_query",
];

/// How long a client tries to reach its router at start, ms.
const CONNECT_TIMEOUT_MS: u64 = 10_000;

/// Who a process is on the bus, which decides what it may publish.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The sim server: every robot's sensor frames, the world, its status.
    Sim,
    /// A robot daemon: its commands, shares, plans, traces, presence and status.
    Robot(Team, RobotId),
    /// A hardware driver standing in for one robot's camera and wheels (`robot --hardware driver`).
    Driver(Team, RobotId),
    /// A team's base station: the team's referee frames and its worldstate copy.
    Basestation(Team),
    /// The RefBox emulator: the ball's placement for restarts.
    Refbox,
    /// A recorder, the live view, a person with the stock zenoh tools: reads only.
    Watcher,
}

impl Role {
    /// The user name this role authenticates with; also the client config's file name.
    pub fn user(self) -> String {
        match self {
            Role::Sim => "sim".into(),
            Role::Robot(t, i) => format!("robot-{t}{i}"),
            Role::Driver(t, i) => format!("driver-{t}{i}"),
            Role::Basestation(t) => format!("basestation-{t}"),
            Role::Refbox => "refbox".into(),
            Role::Watcher => "watcher".into(),
        }
    }

    /// The keys this role may put, and the keys it may answer queries on / hold tokens on.
    fn rights(self, roster: &[(Team, RobotId)]) -> Rights {
        let mut r = Rights::default();
        match self {
            Role::Sim => {
                for &(t, i) in roster {
                    r.put.push(keys::sim_vision(t, i));
                    r.put.push(keys::sim_odom(t, i));
                }
                r.put.push(keys::sim_world());
                r.queryable.push(keys::sim_status());
            }
            Role::Robot(t, i) => {
                r.put.extend([
                    keys::sim_cmd(t, i),
                    keys::hw_cmd(t, i),
                    keys::team_share(t, i),
                    keys::robot_plan(t, i),
                    keys::robot_trace(t, i),
                    keys::robot_boot(t, i),
                ]);
                r.queryable
                    .extend([keys::robot_status(t, i), keys::team_share(t, i)]);
                r.token.push(keys::team_alive(t, i));
            }
            Role::Driver(t, i) => r.put.extend([keys::hw_vision(t, i), keys::hw_odom(t, i)]),
            Role::Basestation(t) => {
                r.put
                    .extend([keys::team_referee(t), keys::team_worldstate(t)]);
                // The referee's current mode, for a robot that starts while a game is on.
                r.queryable.push(keys::team_referee(t));
            }
            Role::Refbox => r.put.push(keys::sim_place()),
            Role::Watcher => {}
        }
        r
    }
}

#[derive(Default)]
struct Rights {
    put: Vec<String>,
    queryable: Vec<String>,
    token: Vec<String>,
}

/// One process's credentials.
#[derive(Debug, Clone)]
pub struct Member {
    pub role: Role,
    pub password: String,
}

/// A deployment: the router's endpoint, the robots on the field and every process's credentials.
#[derive(Debug, Clone)]
pub struct Deployment {
    /// Where the router listens and every client connects, e.g. `tcp/127.0.0.1:7447`.
    pub router: String,
    pub roster: Vec<(Team, RobotId)>,
    pub members: Vec<Member>,
}

impl Deployment {
    /// Every process a match of `roster` has: the sim, a robot per entry, a base station per
    /// team on the field, the RefBox emulator and a watcher (recorder, view, tools); drivers
    /// too with `drivers`. `password` makes each member's secret.
    pub fn for_match(
        router: &str,
        roster: &[(Team, RobotId)],
        drivers: bool,
        mut password: impl FnMut() -> String,
    ) -> Deployment {
        let mut roles = vec![Role::Sim, Role::Refbox, Role::Watcher];
        let mut teams: Vec<Team> = roster.iter().map(|&(t, _)| t).collect();
        teams.sort();
        teams.dedup();
        roles.extend(teams.into_iter().map(Role::Basestation));
        for &(t, i) in roster {
            roles.push(Role::Robot(t, i));
            if drivers {
                roles.push(Role::Driver(t, i));
            }
        }
        Deployment {
            router: router.to_string(),
            roster: roster.to_vec(),
            members: roles
                .into_iter()
                .map(|role| Member {
                    role,
                    password: password(),
                })
                .collect(),
        }
    }

    /// zenoh's user-password dictionary for the router: `user:password` a line.
    pub fn dictionary(&self) -> String {
        self.members
            .iter()
            .map(|m| format!("{}:{}\n", m.role.user(), m.password))
            .collect()
    }

    /// The ACL part of the router's config.
    pub fn access_control(&self) -> Value {
        let mut rules = vec![
            json!({ "id": "forward", "messages": ALL_MESSAGES, "flows": ["egress"],
                    "permission": "allow", "key_exprs": ["**", "@/**"] }),
            json!({ "id": "read", "messages": READ_MESSAGES, "flows": ["ingress"],
                    "permission": "allow", "key_exprs": ["**", "@/**"] }),
            // Each session's own read-only admin space (`@/<zid>/…`), for the stock tools.
            json!({ "id": "admin", "messages": ["declare_queryable", "reply"], "flows": ["ingress"],
                    "permission": "allow", "key_exprs": ["@/**"] }),
        ];
        let mut subjects = vec![json!({
            "id": "everyone",
            "usernames": self.members.iter().map(|m| m.role.user()).collect::<Vec<_>>(),
        })];
        let mut policies =
            vec![json!({ "rules": ["forward", "read", "admin"], "subjects": ["everyone"] })];
        for m in &self.members {
            let user = m.role.user();
            let rights = m.role.rights(&self.roster);
            let mut own = Vec::new();
            for (what, messages, key_exprs) in [
                ("put", vec!["put"], rights.put),
                (
                    "answer",
                    vec!["declare_queryable", "reply"],
                    rights.queryable,
                ),
                ("token", vec!["liveliness_token"], rights.token),
            ] {
                if key_exprs.is_empty() {
                    continue;
                }
                let id = format!("{user}-{what}");
                rules.push(
                    json!({ "id": id, "messages": messages, "flows": ["ingress"],
                                   "permission": "allow", "key_exprs": key_exprs }),
                );
                own.push(id);
            }
            if own.is_empty() {
                continue;
            }
            subjects.push(json!({ "id": user, "usernames": [user] }));
            policies.push(json!({ "rules": own, "subjects": [user] }));
        }
        json!({
            "enabled": true,
            "default_permission": "deny",
            "rules": rules,
            "subjects": subjects,
            "policies": policies,
        })
    }

    /// The router's whole config; `dictionary` is where the dictionary file will be.
    pub fn router_config(&self, dictionary: &Path) -> Value {
        json!({
            "mode": "router",
            "listen": { "endpoints": [self.router] },
            "connect": { "endpoints": [] },
            // No multicast scouting: clients are told where the router is.
            "scouting": { "multicast": { "enabled": false }, "gossip": { "enabled": false } },
            "transport": {
                "link": { "tx": { "lease": 1000, "keep_alive": 4, "queue": { "size": { "data": 8 } } } },
                // Only a dictionary: the router checks others and never opens a link itself.
                "auth": { "usrpwd": { "dictionary_file": dictionary.display().to_string() } },
            },
            "access_control": self.access_control(),
            "adminspace": { "enabled": true, "permissions": { "read": true, "write": false } },
        })
    }

    /// A client's config for `member`: the router its only endpoint, its credentials.
    pub fn client_config(&self, member: &Member) -> Value {
        json!({
            "mode": "client",
            // A robot may boot before the router (a container, a base station switched on
            // late): it tries for 10 s, then gives up with an error rather than waiting
            // forever on a router that refuses it.
            "connect": { "endpoints": [self.router], "timeout_ms": CONNECT_TIMEOUT_MS },
            "listen": { "endpoints": [] },
            "scouting": { "multicast": { "enabled": false } },
            "transport": {
                "link": { "tx": { "lease": 1000, "keep_alive": 4, "queue": { "size": { "data": 8 } } } },
                "auth": { "usrpwd": { "user": member.role.user(), "password": member.password } },
            },
            "adminspace": { "enabled": true, "permissions": { "read": true, "write": false } },
        })
    }

    /// Writes `router.json5`, `users.txt` and one `<user>.json5` a member into `dir` (made with
    /// mode 700; each file mode 600: they hold passwords). The router's config names the
    /// dictionary as `seen_at/users.txt`: where its process will find it (`dir` itself, or a
    /// container's mount point).
    pub fn write(&self, dir: &Path, seen_at: &Path) -> std::io::Result<Written> {
        std::fs::DirBuilder::new()
            .recursive(true)
            .mode(0o700)
            .create(dir)?;
        put_file(&dir.join("users.txt"), &self.dictionary())?;
        let dictionary = seen_at.join("users.txt");
        let router = dir.join("router.json5");
        put_file(
            &router,
            &format!(
                "// The zenoh router with access control (`dynpush router --zenoh {}`), written \
                 by `dynpush acl`.\n{}",
                seen_at.join("router.json5").display(),
                pretty(&self.router_config(&dictionary))
            ),
        )?;
        let mut clients = Vec::new();
        for m in &self.members {
            let user = m.role.user();
            let name = format!("{user}.json5");
            let p = dir.join(&name);
            put_file(
                &p,
                &format!(
                    "// {user}'s zenoh config (`--zenoh {}`), written by `dynpush acl`: keep it \
                     secret, it holds the password.\n{}",
                    seen_at.join(&name).display(),
                    pretty(&self.client_config(m))
                ),
            )?;
            clients.push((m.role, p));
        }
        Ok(Written { router, clients })
    }
}

/// Where `Deployment::write` put the configs.
pub struct Written {
    pub router: PathBuf,
    pub clients: Vec<(Role, PathBuf)>,
}

impl Written {
    pub fn client(&self, role: Role) -> Option<&Path> {
        self.clients
            .iter()
            .find(|(r, _)| *r == role)
            .map(|(_, p)| p.as_path())
    }
}

/// `dynpush acl DIR`: the router's config, its user dictionary and every process's client
/// config for a match of the scenario's robots, each file readable by its owner only.
#[derive(clap::Args, Debug)]
pub struct AclArgs {
    /// Where the files go (made with mode 700 if missing; files of the same names replaced).
    dir: PathBuf,
    /// Whose robots: every robot of this scenario gets a user of its own.
    #[arg(long, default_value = "deploy/scenarios/match-5v5.toml")]
    scenario: PathBuf,
    /// Where the router listens and the clients connect (a compose file names its service).
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    router: String,
    /// Users for hardware drivers too (`driver-A1`, …: a robot run with `--hardware driver`).
    #[arg(long)]
    drivers: bool,
    /// Where the processes will see DIR, if not as DIR (a container's mount point, e.g.
    /// `/acl`): the router's config names its dictionary there.
    #[arg(long, value_name = "PATH")]
    mounted_at: Option<PathBuf>,
}

pub fn write_cmd(a: AclArgs) -> anyhow::Result<std::process::ExitCode> {
    let file = dynpush::scenario::ScenarioFile::load(&a.scenario)?;
    let roster: Vec<(Team, RobotId)> = file.robots.iter().map(|r| (r.team, r.id)).collect();
    // Endpoints are checked here rather than by the first process that fails on them.
    a.router
        .parse::<zenoh::config::EndPoint>()
        .map_err(|e| crate::UsageError(format!("--router {}: {e}", a.router)))?;
    let d = Deployment::for_match(
        &a.router,
        &roster,
        a.drivers,
        crate::shell::team_key::new_secret,
    );
    let w = d
        .write(&a.dir, a.mounted_at.as_deref().unwrap_or(&a.dir))
        .map_err(|e| crate::UsageError(format!("{}: {e}", a.dir.display())))?;
    println!("router: dynpush router --zenoh {}", w.router.display());
    for (role, p) in &w.clients {
        println!("{}: --zenoh {}", role.user(), p.display());
    }
    Ok(std::process::ExitCode::SUCCESS)
}

fn pretty(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap_or_default() + "\n"
}

/// A file readable by its owner only, replaced whole if it was there.
fn put_file(path: &Path, text: &str) -> std::io::Result<()> {
    let _ = std::fs::remove_file(path);
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o600)
        .open(path)?;
    f.write_all(text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shell::zenoh_config::{from_text, EndpointOverrides};

    fn deployment() -> Deployment {
        let mut n = 0;
        Deployment::for_match(
            "tcp/127.0.0.1:7447",
            &[(Team::A, 1), (Team::A, 2), (Team::B, 1)],
            true,
            || {
                n += 1;
                format!("pw{n}")
            },
        )
    }

    #[test]
    fn every_config_it_writes_is_one_zenoh_reads() {
        let d = deployment();
        let router = d.router_config(Path::new("/tmp/users.txt"));
        from_text(&router.to_string(), "router", &EndpointOverrides::default()).unwrap();
        for m in &d.members {
            from_text(
                &d.client_config(m).to_string(),
                "client",
                &EndpointOverrides::default(),
            )
            .unwrap();
        }
    }

    #[test]
    fn each_process_has_its_own_user_and_only_robots_hold_tokens() {
        let d = deployment();
        let users: Vec<String> = d.members.iter().map(|m| m.role.user()).collect();
        let mut unique = users.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), users.len(), "{users:?}");
        // sim, refbox, watcher, 2 base stations, 3 robots and 3 drivers.
        assert_eq!(users.len(), 11);
        assert_eq!(d.dictionary().lines().count(), 11);
        let acl = d.access_control();
        let tokens: Vec<&Value> = acl["rules"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| {
                r["messages"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|m| m == "liveliness_token")
            })
            .collect();
        // The router forwards tokens (egress); only the three robots may hold one (ingress).
        assert_eq!(tokens.len(), 4, "{tokens:?}");
        assert!(tokens
            .iter()
            .any(|r| r["key_exprs"][0] == "dynpush/team/A/2/alive"));
    }

    #[test]
    fn a_robot_may_put_only_its_own_keys() {
        let d = deployment();
        let acl = d.access_control();
        let rule = acl["rules"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["id"] == "robot-A2-put")
            .unwrap();
        let keys: Vec<&str> = rule["key_exprs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k.as_str().unwrap())
            .collect();
        assert!(keys.contains(&"dynpush/team/A/2/share"), "{keys:?}");
        assert!(keys.contains(&"dynpush/sim/A/2/cmd"), "{keys:?}");
        assert!(
            keys.iter().all(|k| k.contains("/A/2/")),
            "nothing of a teammate's or the referee's: {keys:?}"
        );
        assert_eq!(acl["default_permission"], "deny");
    }

    #[test]
    fn the_files_are_written_for_their_owner_only() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("dynpush-acl-unit-{}", std::process::id()));
        let w = deployment().write(&dir, &dir).unwrap();
        for p in std::iter::once(&w.router).chain(w.clients.iter().map(|(_, p)| p)) {
            let mode = std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o600, "{}", p.display());
        }
        let text = std::fs::read_to_string(&w.router).unwrap();
        assert!(text.contains(&dir.join("users.txt").display().to_string()));
        assert!(w.client(Role::Robot(Team::B, 1)).is_some());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
