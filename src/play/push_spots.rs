//! Where a `dynpush` depth pass may go: the mu-field's best spots (report §3.5) among those a
//! push can turn into the goal and, in a game, those the pass can reach past the opponents now.
//! The passer searches them; the team play's skill selector asks whether there is one at all
//! before it chooses the push (a chance of zero is a push the passer would decline).

use super::pass_race::PassRace;
use crate::field::{Field, GoalSide};
use crate::geom::{Circle, Vec2};
use crate::lanes::shot_aim_past_keeper;
use crate::mu::{MuField, MuGrid, Peak, TopRanking};
use crate::push::depth_pass::{
    best_spots, best_spots_where, deflection_rad, lane_clear, spot_grid, DepthPassInput,
    DepthPassParams, SPOT_SEPARATION_M,
};

/// The least turn a `dynpush` push is planned for. Below 40° no plan exists at all (the planned
/// 2.5 m/s arrival and the slowest push speed; `push_plan`'s test scans it); between 40° and 50°
/// plans exist but go wide: measured on the drill family's tuning set (1 600 trials), pushes
/// turning the ball 40–50° went wide in 41 of 599, 50–60° in 6 of 743.
pub const MIN_DEFLECTION_RAD: f64 = 50.0 * std::f64::consts::PI / 180.0;
/// The longest push planned: pushed from further than this the ball went wide in 23 of 88
/// (same runs; 1–2 % up to 6 m): a degree of face angle is 12 cm at the goal from 7 m.
pub const MAX_PUSH_M: f64 = 7.0;
/// Extra width of the pass lane beyond ball and obstacle radii: the kick's direction noise.
pub const LANE_MARGIN_M: f64 = 0.15;
/// In a game, extra width a pass lane must have when a spot is chosen, beyond what keeps a
/// chosen plan (hysteresis): opponents never stand still, and a spot whose lane was barely clear
/// lost it within 100 ms (157 of 164 plans dropped in 8 games lost the pass lane, most of them
/// at the next check).
pub const GAME_LANE_SLACK_M: f64 = 0.3;
/// In a game, the longest push planned: a keeper on its line needs ≈ 0.6 s to step 0.4 m
/// across onto the pushed ball's path, in which a ball pushed at 5–6 m/s rolls 3–3.5 m.
pub const GAME_MAX_PUSH_M: f64 = 4.0;
/// An opponent this near the attacked goal line, in front of the goal, is its keeper.
const KEEPER_ZONE_M: f64 = 1.2;
/// Grid rows the passer's search evaluates per tick: a half field is 46 rows of 61
/// cells (2014 field, 0.2 m), 0.3–0.7 ms in one tick here; 8 rows make each tick's share
/// ≈ 50–120 µs and the grid 6–7 ticks long, against a check every 100 ms.
pub const SEARCH_ROWS_PER_TICK: usize = 8;
/// The team play's searches in a game (the ball player's look for a push, the set play) run in
/// the background all the time: their candidate checks per tick (each a lane and a view of the
/// goal past nine robots, 2–4 µs; a whole ranking was up to 2 ms in one tick, `dynpush bench`)
/// ...
pub const GAME_CHECKS_PER_TICK: usize = 12;
/// ... and their grid rows per tick, so that each tick's share stays a few tens of µs.
pub const GAME_ROWS_PER_TICK: usize = 4;

/// What the search looks at.
#[derive(Debug, Clone, Copy)]
pub struct SpotQuery<'a> {
    pub field: &'a Field,
    pub params: &'a DepthPassParams,
    pub ball: Vec2,
    pub pusher: Vec2,
    /// Where the push goes in a drill; in a game only its side of the field counts.
    pub push_target: Vec2,
    /// In a game each spot pushes at the open part of the goal as seen from it (see
    /// `PlayContext::aim_open_goal`).
    pub aim_open_goal: bool,
    pub obstacles: &'a [Circle],
    pub ball_radius_m: f64,
    /// In a game: a spot some opponent reaches the pass's path before the ball is left out.
    pub race: Option<PassRace>,
}

impl SpotQuery<'_> {
    pub fn attacked_side(&self) -> GoalSide {
        GoalSide::toward(self.push_target)
    }

    /// Where a push from `spot` is aimed: the open part of the goal seen from there (a game),
    /// or the drill's target; `None` when the goal is shut from there.
    pub fn aim_from(&self, spot: Vec2) -> Option<Vec2> {
        if !self.aim_open_goal {
            return Some(self.push_target);
        }
        shot_aim_past_keeper(
            self.field,
            self.attacked_side(),
            spot,
            self.obstacles,
            self.ball_radius_m,
        )
        .map(|a| a.aim)
    }
}

/// The `k` best spots (and the grid they came from). A face meeting the ball cannot turn it
/// through less than about 45° (the push speed is at least `MIN_PUSH_MPS`; eq. 3.2–3.4), and a
/// long push goes wide: such spots are left out before the k best are taken, or on a long pass
/// along the field they fill the whole list. In a game the aim is the one seen from the spot,
/// and a spot the pass cannot reach past the opponents standing now is left out too: a robot
/// blocking the ball player stands in the straight lanes, and the best spots are behind it.
pub fn push_spots(q: &SpotQuery, k: usize) -> (Vec<Peak>, MuGrid) {
    with_input(q, |inp| best_spots_where(inp, q.params, k, |p| keep(q, p)))
}

/// The report's search (§2.2.4): the field's `k` best spots, nothing left out.
pub fn report_spots(q: &SpotQuery, k: usize) -> (Vec<Peak>, MuGrid) {
    with_input(q, |inp| best_spots(inp, q.params, k))
}

/// `push_spots` (or `report_spots`) spread over several ticks: the mu-field is the one of the
/// query it started from; `advance` evaluates a few grid rows at a time (a whole half field is
/// 0.3–0.7 ms here, more than a 1 kHz tick may spend), and `spots` takes the best, checked
/// against the query of the tick that asks.
#[derive(Debug, Clone)]
pub struct SpotSearch {
    field: MuField,
    grid: MuGrid,
    /// The ranking under way once the grid is whole (`rank`).
    ranking: Option<TopRanking>,
}

impl SpotSearch {
    pub fn start(q: &SpotQuery) -> Self {
        let (field, grid) = with_input(q, |inp| spot_grid(inp, q.params));
        SpotSearch {
            field,
            grid,
            ranking: None,
        }
    }

    pub fn is_done(&self) -> bool {
        self.grid.is_full()
    }

    /// Evaluates up to `rows` more rows; true once the grid is whole.
    pub fn advance(&mut self, rows: usize) -> bool {
        self.grid.fill_rows(&self.field, rows)
    }

    /// The `k` best spots: among those `push_spots` keeps when `filtered`, else the field's best
    /// (`report_spots`). The grid must be whole.
    pub fn spots(mut self, q: &SpotQuery, k: usize, filtered: bool) -> (Vec<Peak>, MuGrid) {
        let top = self.rank(q, k, filtered, usize::MAX).unwrap_or_default();
        (top, self.grid)
    }

    /// `spots` a share at a time: up to `checks` candidate checks against `q` (the asking
    /// tick's), the spots on the call that ends the ranking. The grid must be whole.
    pub fn rank(
        &mut self,
        q: &SpotQuery,
        k: usize,
        filtered: bool,
        checks: usize,
    ) -> Option<Vec<Peak>> {
        debug_assert!(self.grid.is_full());
        let mut ranking = self
            .ranking
            .take()
            .unwrap_or_else(|| TopRanking::new(&self.grid, k, SPOT_SEPARATION_M));
        if ranking.step(&self.grid, checks, |p| !filtered || keep(q, p)) {
            return Some(ranking.into_peaks());
        }
        self.ranking = Some(ranking);
        None
    }

    /// The mu-field's grid (whole once `is_done`).
    pub fn into_grid(self) -> MuGrid {
        self.grid
    }
}

/// A whole spot search spread over ticks, both its parts, against the query it started from
/// (the moment it looked): the grid a few rows a tick, then the ranking a few checks a tick.
/// The team play's searches (is there a push at all, our restart's set play) run this way: in a
/// game each whole search took 2–7 ms (`dynpush bench`: every candidate's lane and view of the
/// goal checked past nine robots), several ticks' worth of a 1 kHz loop.
#[derive(Debug, Clone)]
pub struct SlicedSpots {
    search: SpotSearch,
    k: usize,
    filtered: bool,
    query: OwnedQuery,
}

/// A `SpotQuery`'s own values (the field and the parameters are the brain's, given each time).
#[derive(Debug, Clone)]
struct OwnedQuery {
    ball: Vec2,
    pusher: Vec2,
    push_target: Vec2,
    aim_open_goal: bool,
    obstacles: Vec<Circle>,
    ball_radius_m: f64,
    race: Option<PassRace>,
}

impl OwnedQuery {
    fn get<'a>(&'a self, field: &'a Field, params: &'a DepthPassParams) -> SpotQuery<'a> {
        SpotQuery {
            field,
            params,
            ball: self.ball,
            pusher: self.pusher,
            push_target: self.push_target,
            aim_open_goal: self.aim_open_goal,
            obstacles: &self.obstacles,
            ball_radius_m: self.ball_radius_m,
            race: self.race,
        }
    }
}

impl SlicedSpots {
    /// `push_spots(q, k)` when `filtered`, else `report_spots(q, k)`, begun.
    pub fn start(q: &SpotQuery, k: usize, filtered: bool) -> Self {
        SlicedSpots {
            search: SpotSearch::start(q),
            k,
            filtered,
            query: OwnedQuery {
                ball: q.ball,
                pusher: q.pusher,
                push_target: q.push_target,
                aim_open_goal: q.aim_open_goal,
                obstacles: q.obstacles.to_vec(),
                ball_radius_m: q.ball_radius_m,
                race: q.race,
            },
        }
    }

    /// The query this search answers (`field` and `params` as it was started with).
    pub fn query<'a>(&'a self, field: &'a Field, params: &'a DepthPassParams) -> SpotQuery<'a> {
        self.query.get(field, params)
    }

    /// One tick's share: up to `rows` grid rows, else up to `checks` of the ranking. The
    /// spots, best first, on the tick the ranking ends (exactly the one-shot search's).
    pub fn step(
        &mut self,
        field: &Field,
        params: &DepthPassParams,
        rows: usize,
        checks: usize,
    ) -> Option<Vec<Peak>> {
        if !self.search.is_done() {
            self.search.advance(rows);
            return None;
        }
        let q = self.query.get(field, params);
        self.search.rank(&q, self.k, self.filtered, checks)
    }
}

fn with_input<R>(q: &SpotQuery, f: impl FnOnce(&DepthPassInput) -> R) -> R {
    let opponents: Vec<Vec2> = q.obstacles.iter().map(|o| o.centre).collect();
    let mates = [q.pusher];
    f(&DepthPassInput {
        field: q.field,
        ball: q.ball,
        pusher: q.pusher,
        target: q.push_target,
        teammates: &mates,
        opponents: &opponents,
    })
}

fn keep(q: &SpotQuery, p: Vec2) -> bool {
    let lane_m = q.ball_radius_m + LANE_MARGIN_M + GAME_LANE_SLACK_M;
    if q.aim_open_goal && !lane_clear(q.ball, p, q.obstacles, lane_m) {
        return false;
    }
    q.aim_from(p).is_some_and(|t| {
        let max_push = if q.aim_open_goal {
            GAME_MAX_PUSH_M
        } else {
            MAX_PUSH_M
        };
        deflection_rad(q.ball, p, t) >= MIN_DEFLECTION_RAD && p.distance(t) <= max_push
    }) && q.race.is_none_or(|r| {
        let chasers = q.obstacles.iter().filter(|o| !in_keeper_zone(q, o.centre));
        !r.opponent_first(q.ball, p, chasers, q.ball_radius_m)
    })
}

/// Where the keeper of the attacked goal stands: it keeps to its line (`strategy::keeper`), so it
/// does not run out after a pass; the push's aim past it is its part.
fn in_keeper_zone(q: &SpotQuery, p: Vec2) -> bool {
    let line = q.field.goal_centre(q.attacked_side());
    (p.y - line.y).abs() <= KEEPER_ZONE_M && p.x.abs() <= q.field.goal_width_m / 2.0 + 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    fn query<'a>(
        field: &'a Field,
        params: &'a DepthPassParams,
        obstacles: &'a [Circle],
    ) -> SpotQuery<'a> {
        SpotQuery {
            field,
            params,
            ball: Vec2::new(-2.0, -2.0),
            pusher: Vec2::new(2.5, 3.0),
            push_target: field.goal_centre(GoalSide::PlusY),
            aim_open_goal: false,
            obstacles,
            ball_radius_m: 0.11,
            race: None,
        }
    }

    #[test]
    fn a_search_spread_over_ticks_finds_what_one_search_finds() {
        let field = Field::MSL2014;
        let params = DepthPassParams::default();
        let obstacles = [
            Circle {
                centre: Vec2::new(1.0, 3.0),
                radius_m: 0.26,
            },
            Circle {
                centre: Vec2::new(0.0, 8.6),
                radius_m: 0.26,
            },
        ];
        for game in [false, true] {
            let mut q = query(&field, &params, &obstacles);
            q.aim_open_goal = game;
            let (top, grid) = push_spots(&q, 12);
            let mut job = SpotSearch::start(&q);
            while !job.advance(8) {}
            assert!(job.is_done());
            let (top2, grid2) = job.spots(&q, 12, true);
            assert_eq!(top2, top);
            assert_eq!(grid2.values, grid.values);
            let (report, _) = report_spots(&q, 5);
            let mut job = SpotSearch::start(&q);
            while !job.advance(8) {}
            assert_eq!(job.spots(&q, 5, false).0, report);
            // Both parts a share a tick, against the query it began with.
            for (k, filtered, want) in [(12, true, &top), (5, false, &report)] {
                let mut sliced = SlicedSpots::start(&q, k, filtered);
                let mut ticks = 1;
                let found = loop {
                    if let Some(f) = sliced.step(&field, &params, 4, 3) {
                        break f;
                    }
                    ticks += 1;
                };
                assert_eq!(&found, want, "game {game}, k {k}");
                assert!(ticks > grid.ny / 4, "{ticks} ticks");
                assert_eq!(sliced.query(&field, &params).ball, q.ball);
            }
        }
    }

    #[test]
    fn every_spot_is_one_a_push_can_turn_into_its_aim() {
        let field = Field::MSL2014;
        let params = DepthPassParams::default();
        let obstacles = [Circle {
            centre: Vec2::new(0.0, 7.8),
            radius_m: 0.26,
        }];
        for open in [false, true] {
            let q = SpotQuery {
                aim_open_goal: open,
                ..query(&field, &params, &obstacles)
            };
            let (spots, _) = push_spots(&q, 12);
            assert!(!spots.is_empty(), "open goal {open}: no spot at all");
            for s in &spots {
                let aim = q.aim_from(s.pos).expect("a spot with no aim was kept");
                assert!(deflection_rad(q.ball, s.pos, aim) >= MIN_DEFLECTION_RAD);
                assert!(s.pos.distance(aim) <= MAX_PUSH_M);
            }
        }
    }

    #[test]
    fn in_a_game_spots_behind_the_robot_blocking_the_ball_are_left_out() {
        let field = Field::MSL2014;
        let params = DepthPassParams::default();
        let goal = field.goal_centre(GoalSide::PlusY);
        let ball = Vec2::new(-2.0, -2.0);
        // Where a team's ball player blocks: goal side of the ball, 0.8 m off it.
        let to_goal = (goal - ball).normalized().unwrap();
        let blocker = [Circle {
            centre: ball + to_goal * 0.8,
            radius_m: 0.26,
        }];
        let free = SpotQuery {
            aim_open_goal: true,
            ..query(&field, &params, &[])
        };
        let blocked = SpotQuery {
            aim_open_goal: true,
            ..query(&field, &params, &blocker)
        };
        let (open_spots, _) = push_spots(&free, 12);
        let (spots, _) = push_spots(&blocked, 12);
        let shut = |p: Vec2| !lane_clear(ball, p, &blocker, 0.11 + LANE_MARGIN_M);
        assert!(
            open_spots.iter().any(|s| shut(s.pos)),
            "the blocker shuts none of the free field's best spots: the test shows nothing"
        );
        assert!(spots.iter().all(|s| !shut(s.pos)));
        // A drill keeps the static check for the passer's own lane test, after the search.
        let drill = SpotQuery {
            aim_open_goal: false,
            ..blocked
        };
        assert!(push_spots(&drill, 12).0.iter().any(|s| shut(s.pos)));
    }
}
