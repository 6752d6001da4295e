//! A sweep: a lab run repeated over the cells of a grid of axes (world parameters such as the
//! robots' top speed or the camera's rate, the field, what each side plays, the loss), every cell
//! the same number of games or trials from the same seeds. A sweep file names its base run and
//! its axes; each cell is a whole `RunSpec` (its scenario's text with the cell's values written
//! in), split into shards like any run.

use std::fmt::Write;

use serde::{Deserialize, Serialize};

use super::report::LabReport;
use super::run_spec::{CellSpec, RunKind, RunSpec};
use super::shard::Shard;
use crate::config::{Planner, TeamSetup};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepToml {
    name: String,
    /// A match scenario: whole games in every cell ...
    #[serde(rename = "match")]
    match_file: Option<String>,
    /// ... or a drill scenario: trials.
    scenario: Option<String>,
    games: Option<u64>,
    trials: Option<u64>,
    half_s: Option<f64>,
    seed: Option<u64>,
    planner: Option<String>,
    planner_a: Option<String>,
    planner_b: Option<String>,
    #[serde(default)]
    loss: f64,
    #[serde(default)]
    delay_ms: f64,
    /// Shards per cell.
    shards: Option<u64>,
    #[serde(default)]
    axis: Vec<AxisToml>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisToml {
    key: String,
    values: Vec<toml::Value>,
}

/// What an axis changes.
#[derive(Debug, Clone, PartialEq)]
enum AxisKey {
    /// `[params.SECTION] KEY` of the scenario.
    Param(String, String),
    Field,
    Planner,
    PlannerA,
    PlannerB,
    /// Both teams' robot profile (the scenario's `[profiles]`).
    Profile,
    Loss,
    DelayMs,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    key: AxisKey,
    /// As written in the sweep file.
    pub name: String,
    pub values: Vec<toml::Value>,
}

impl Axis {
    /// The axis named for a person, with its unit from the key's suffix.
    pub fn label(&self) -> String {
        axis_label(&self.name)
    }
}

/// An axis key named for a person, with its unit from the key's suffix
/// (`robot.v_max_mps` → `robot v max (m/s)`).
pub fn axis_label(name: &str) -> String {
    {
        let unit = [
            ("_mps2", "m/s²"),
            ("_mps", "m/s"),
            ("_radps", "rad/s"),
            ("_hz", "Hz"),
            ("_ms", "ms"),
            ("_deg", "°"),
            ("_m", "m"),
            ("_s", "s"),
        ]
        .iter()
        .find(|(s, _)| name.ends_with(s));
        match unit {
            Some((suffix, u)) => {
                let stem = name.trim_end_matches(suffix).replace(['.', '_'], " ");
                format!("{stem} ({u})")
            }
            None if name == "loss" => "team-message loss (0–1)".into(),
            None => name.replace(['.', '_'], " "),
        }
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A sweep as its file describes it.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub name: String,
    /// The sweep file's hash: the cells of one sweep file belong together.
    pub hash: String,
    /// The base scenario's path as the file gives it (relative to the sweep file).
    pub scenario_path: String,
    kind: RunKind,
    seed: Option<u64>,
    loss: f64,
    delay_ms: f64,
    pub shards: u64,
    pub axes: Vec<Axis>,
}

fn setup(s: &Option<String>, what: &str) -> Result<TeamSetup, String> {
    TeamSetup::parse(s.as_deref().unwrap_or("dynpush")).map_err(|e| format!("{what}: {e}"))
}

impl Sweep {
    pub fn parse(text: &str) -> Result<Sweep, String> {
        let t: SweepToml = toml::from_str(text).map_err(|e| e.to_string())?;
        let (scenario_path, kind) = match (&t.match_file, &t.scenario) {
            (Some(m), None) => (
                m.clone(),
                RunKind::Match {
                    matches: t.games.unwrap_or(100),
                    half_s: t.half_s.unwrap_or(120.0),
                    teams: [
                        setup(&t.planner_a, "planner_a")?,
                        setup(&t.planner_b, "planner_b")?,
                    ],
                },
            ),
            (None, Some(s)) => (
                s.clone(),
                RunKind::Drill {
                    trials: t.trials.unwrap_or(500),
                    planner: Planner::parse(t.planner.as_deref().unwrap_or("dynpush"))
                        .map_err(|e| format!("planner: {e}"))?,
                },
            ),
            _ => return Err("a sweep names either `match` or `scenario`".into()),
        };
        let total = match kind {
            RunKind::Match {
                matches, half_s, ..
            } => {
                if !(half_s > 0.0 && half_s <= 3600.0) {
                    return Err(format!("half_s must lie in (0, 3600], got {half_s}"));
                }
                matches
            }
            RunKind::Drill { trials, .. } => trials,
        };
        if total == 0 || total > 1_000_000 {
            return Err(format!(
                "games or trials per cell: 1..=1000000, got {total}"
            ));
        }
        if !(0.0..=1.0).contains(&t.loss) || !(0.0..=10_000.0).contains(&t.delay_ms) {
            return Err("loss must lie in 0..=1 and delay_ms in 0..=10000".into());
        }
        let shards = t.shards.unwrap_or(1);
        if shards == 0 || shards > total {
            return Err(format!("shards per cell: 1..={total}, got {shards}"));
        }
        let mut axes = Vec::new();
        for a in &t.axis {
            let key = match a.key.as_str() {
                "field" => AxisKey::Field,
                "planner" => AxisKey::Planner,
                "planner_a" => AxisKey::PlannerA,
                "planner_b" => AxisKey::PlannerB,
                "profile" => AxisKey::Profile,
                "loss" => AxisKey::Loss,
                "delay_ms" => AxisKey::DelayMs,
                k => match k.split_once('.') {
                    Some((section, key)) if !key.contains('.') => {
                        AxisKey::Param(section.to_string(), key.to_string())
                    }
                    _ => return Err(format!("axis `{k}`: expected SECTION.KEY of the scenario's [params], field, planner, planner_a, planner_b, loss or delay_ms")),
                },
            };
            if a.values.is_empty() {
                return Err(format!("axis `{}` has no values", a.key));
            }
            axes.push(Axis {
                key,
                name: a.key.clone(),
                values: a.values.clone(),
            });
        }
        let cells: usize = axes.iter().map(|a| a.values.len()).product();
        if cells > 10_000 {
            return Err(format!("{cells} cells: at most 10000"));
        }
        Ok(Sweep {
            name: t.name,
            hash: blake3::hash(text.as_bytes()).to_hex()[..12].to_string(),
            scenario_path,
            kind,
            seed: t.seed,
            loss: t.loss,
            delay_ms: t.delay_ms,
            shards,
            axes,
        })
    }

    /// Cells in the grid (the first axis varies slowest).
    pub fn cell_count(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    /// Each axis's value index in cell `c`.
    pub fn coordinates(&self, c: u64) -> Vec<usize> {
        let mut rest = c;
        let mut out = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len() as u64;
            out[k] = (rest % n) as usize;
            rest /= n;
        }
        out
    }

    /// Every (cell, shard) to run: what an engine's array task `k` runs.
    pub fn tasks(&self) -> Vec<(u64, Shard)> {
        (0..self.cell_count())
            .flat_map(|c| {
                (0..self.shards).map(move |index| {
                    (
                        c,
                        Shard {
                            index,
                            count: self.shards,
                        },
                    )
                })
            })
            .collect()
    }

    /// Cell `c`'s run: the base scenario's text (read from `source`) with the cell's values
    /// written in, checked as a scenario.
    pub fn cell(
        &self,
        c: u64,
        source: &str,
        scenario_text: &str,
        version: &str,
    ) -> Result<RunSpec, String> {
        let mut scn: toml::Table = scenario_text
            .parse()
            .map_err(|e| format!("{source}: {e}"))?;
        let mut kind = self.kind.clone();
        let (mut loss, mut delay_ms) = (self.loss, self.delay_ms);
        let coords = self.coordinates(c);
        let mut values = Vec::new();
        for (a, &k) in self.axes.iter().zip(&coords) {
            let v = &a.values[k];
            values.push((a.name.clone(), value_text(v)));
            let bad = |what: &str| format!("axis `{}`, value {}: {what}", a.name, value_text(v));
            match (&a.key, &mut kind) {
                (AxisKey::Param(section, key), _) => {
                    let params = scn
                        .entry("params")
                        .or_insert_with(|| toml::Value::Table(Default::default()));
                    let sec = params
                        .as_table_mut()
                        .ok_or_else(|| bad("the scenario's params is not a table"))?
                        .entry(section.clone())
                        .or_insert_with(|| toml::Value::Table(Default::default()));
                    sec.as_table_mut()
                        .ok_or_else(|| bad("not a table"))?
                        .insert(key.clone(), v.clone());
                }
                (AxisKey::Profile, _) => {
                    let name = toml::Value::String(value_text(v));
                    let t: toml::Table = [("A".to_string(), name.clone()), ("B".to_string(), name)]
                        .into_iter()
                        .collect();
                    scn.insert("profiles".into(), toml::Value::Table(t));
                }
                (AxisKey::Field, _) => {
                    scn.insert("field".into(), v.clone());
                }
                (AxisKey::Loss, _) => loss = number(v).ok_or_else(|| bad("a number"))?,
                (AxisKey::DelayMs, _) => delay_ms = number(v).ok_or_else(|| bad("a number"))?,
                (AxisKey::Planner, RunKind::Drill { planner, .. }) => {
                    *planner = Planner::parse(&value_text(v)).map_err(|e| bad(&e))?
                }
                (AxisKey::PlannerA, RunKind::Match { teams, .. }) => {
                    teams[0] = TeamSetup::parse(&value_text(v)).map_err(|e| bad(&e))?
                }
                (AxisKey::PlannerB, RunKind::Match { teams, .. }) => {
                    teams[1] = TeamSetup::parse(&value_text(v)).map_err(|e| bad(&e))?
                }
                _ => return Err(bad("does not apply to this kind of run")),
            }
        }
        let text = toml::to_string(&scn).map_err(|e| e.to_string())?;
        let file = crate::scenario::ScenarioFile::parse(source, &text)
            .map_err(|e| format!("cell {c} ({values:?}): {e}"))?;
        Ok(RunSpec {
            kind,
            source: source.to_string(),
            scenario_text: text,
            seed: self.seed.unwrap_or(file.seed),
            loss,
            delay_us: (delay_ms * 1000.0).round() as u64,
            jitter_us: 0,
            burst: 0.0,
            version: version.to_string(),
            cell: Some(CellSpec {
                sweep: format!("{} {}", self.name, self.hash),
                index: c,
                cells: self.cell_count(),
                values,
            }),
            hardware: Vec::new(),
            profiles: [None, None],
        })
    }
}

/// One cell of a sweep's summary.
#[derive(Debug, Clone, Serialize)]
pub struct CellSummary {
    pub index: u64,
    pub values: Vec<(String, String)>,
    /// The cell's figure: the goal difference a game of the first setup (a match sweep) or the
    /// success rate (a drill sweep), with its 95 % interval.
    pub value: f64,
    pub ci95: [f64; 2],
    /// A match sweep's pushes of the first setup: tried, made (the pass met), scored (a goal
    /// within 8 s), and their fates.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pushes: Option<PushFigures>,
    pub games_or_trials: u64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PushFigures {
    pub setup: String,
    pub tried: u32,
    pub made: u32,
    pub scored: u32,
    pub fates: std::collections::BTreeMap<String, u32>,
    /// How the other side's keeper answered the pushes made (`push_reaction.rs`).
    pub keeper: super::ReactionSummary,
}

/// What the sweep found, cell by cell.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    pub sweep: String,
    /// `goal_difference` (match) or `success_rate` (drill).
    pub figure: &'static str,
    pub axes: Vec<String>,
    pub cells: Vec<CellSummary>,
}

/// The fates of a push that was made (its pass met by a teammate).
const MADE: [&str; 5] = ["scored", "saved", "blocked", "pushed_out", "pushed_lost"];

pub fn sweep_report(sweep: &str, axes: Vec<String>, cells: &[(RunSpec, LabReport)]) -> SweepReport {
    let mut figure = "goal_difference";
    let cells = cells
        .iter()
        .map(|(spec, r)| {
            let (value, ci95, pushes, n) = match r {
                LabReport::Match(m) => (
                    m.goal_difference,
                    m.goal_difference_ci95,
                    Some(PushFigures {
                        setup: m.a.setup.clone(),
                        tried: m.a.pushes_tried,
                        made: MADE.iter().filter_map(|k| m.a.push_fates.get(*k)).sum(),
                        scored: m.a.pushes_scored,
                        fates: m.a.push_fates.clone(),
                        keeper: *m.a.keeper_reaction,
                    }),
                    m.matches,
                ),
                LabReport::Drill(d) => {
                    figure = "success_rate";
                    (d.success_rate, d.wilson95, None, d.trials)
                }
            };
            CellSummary {
                index: spec.cell.as_ref().map_or(0, |c| c.index),
                values: spec
                    .cell
                    .as_ref()
                    .map_or_else(Vec::new, |c| c.values.clone()),
                value,
                ci95,
                pushes,
                games_or_trials: n,
            }
        })
        .collect();
    SweepReport {
        sweep: sweep.to_string(),
        figure,
        axes,
        cells,
    }
}

/// The sweep as an SVG heat map: the first axis across, the second down, one panel for each
/// combination of the others; each cell its figure and interval, coloured by the figure.
pub fn heat_map(r: &SweepReport) -> String {
    const CW: f64 = 130.0;
    const CH: f64 = 54.0;
    let labels = |k: usize| -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for c in &r.cells {
            if let Some((_, x)) = c.values.get(k) {
                if !v.contains(x) {
                    v.push(x.clone());
                }
            }
        }
        if v.is_empty() {
            v.push(String::new());
        }
        v
    };
    let xs = labels(0);
    let ys = labels(1);
    let panel_of = |c: &CellSummary| -> Vec<String> {
        c.values
            .iter()
            .skip(2)
            .map(|(k, v)| format!("{k} = {v}"))
            .collect()
    };
    let mut panels: Vec<Vec<String>> = Vec::new();
    for c in &r.cells {
        let p = panel_of(c);
        if !panels.contains(&p) {
            panels.push(p);
        }
    }
    let (left, top) = (170.0, 80.0);
    let pw = left + CW * xs.len() as f64 + 30.0;
    let ph = top + CH * ys.len() as f64 + 50.0;
    let (w, h) = (pw.max(560.0), ph * panels.len() as f64 + 20.0);
    let lim = r
        .cells
        .iter()
        .map(|c| c.value.abs())
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let colour = |v: f64| -> String {
        if r.figure == "success_rate" {
            let g = (255.0 * v.clamp(0.0, 1.0)) as u8;
            return format!("rgb({},{},{})", 255 - g, 200, 255 - g / 2);
        }
        let t = (v / lim).clamp(-1.0, 1.0);
        let (rr, gg, bb) = if t >= 0.0 {
            (255.0 * (1.0 - t), 255.0 * (1.0 - 0.5 * t), 255.0)
        } else {
            (255.0, 255.0 * (1.0 + 0.5 * t), 255.0 * (1.0 + t))
        };
        format!("rgb({:.0},{:.0},{:.0})", rr, gg, bb)
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let figure = if r.figure == "success_rate" {
        "success rate (95 % Wilson)"
    } else {
        "goal difference a game, first setup − second (95 %)"
    };
    for (pi, panel) in panels.iter().enumerate() {
        let y0 = pi as f64 * ph;
        let title = format!(
            "{}{}{}",
            r.sweep,
            if panel.is_empty() { "" } else { " — " },
            panel.join(", ")
        );
        let _ = writeln!(
            s,
            r#"<text x="10" y="{:.0}" font-size="14">{}</text>"#,
            y0 + 18.0,
            esc(&title)
        );
        let _ = writeln!(
            s,
            r#"<text x="10" y="{:.0}" font-size="11">{}</text>"#,
            y0 + 32.0,
            esc(figure)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.0}" y="{:.0}" font-size="12" text-anchor="middle">{}</text>"#,
            left + CW * xs.len() as f64 / 2.0,
            y0 + 54.0,
            esc(r.axes.first().map_or("", |a| a.as_str()))
        );
        let _ = writeln!(
            s,
            r#"<text x="12" y="{:.0}" font-size="12">{}</text>"#,
            y0 + top + CH * ys.len() as f64 / 2.0,
            esc(r.axes.get(1).map_or("", |a| a.as_str()))
        );
        for (i, x) in xs.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{:.0}" y="{:.0}" font-size="12" text-anchor="middle">{}</text>"#,
                left + CW * (i as f64 + 0.5),
                y0 + top - 8.0,
                esc(x)
            );
        }
        for (j, y) in ys.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{:.0}" y="{:.0}" font-size="12" text-anchor="end">{}</text>"#,
                left - 8.0,
                y0 + top + CH * (j as f64 + 0.55),
                esc(y)
            );
        }
        for c in r.cells.iter().filter(|c| &panel_of(c) == panel) {
            let at = |k: usize, axis: &[String]| {
                c.values
                    .get(k)
                    .and_then(|(_, v)| axis.iter().position(|a| a == v))
                    .unwrap_or(0) as f64
            };
            let (cx, cy) = (left + CW * at(0, &xs), y0 + top + CH * at(1, &ys));
            let _ = writeln!(
                s,
                r##"<rect x="{cx:.0}" y="{cy:.0}" width="{CW:.0}" height="{CH:.0}" fill="{}" stroke="#888"/>"##,
                colour(c.value)
            );
            let (main, range) = if r.figure == "success_rate" {
                (
                    format!("{:.1} %", 100.0 * c.value),
                    format!("{:.1}–{:.1} %", 100.0 * c.ci95[0], 100.0 * c.ci95[1]),
                )
            } else {
                (
                    format!("{:+.3}", c.value),
                    format!("{:+.2} … {:+.2}", c.ci95[0], c.ci95[1]),
                )
            };
            let _ = writeln!(
                s,
                r#"<text x="{:.0}" y="{:.0}" font-size="15" text-anchor="middle">{}</text>"#,
                cx + CW / 2.0,
                cy + 23.0,
                esc(&main)
            );
            let _ = writeln!(
                s,
                r#"<text x="{:.0}" y="{:.0}" font-size="11" text-anchor="middle">{}</text>"#,
                cx + CW / 2.0,
                cy + 41.0,
                esc(&range)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
