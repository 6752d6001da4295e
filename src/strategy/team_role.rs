//! The five roles of a team (report §2.2, docs/src/architecture/team-play.md), as assigned every tick.

use dynpush_proto::team::RoleTag;
use serde::Serialize;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, strum::IntoStaticStr,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum TeamRole {
    Keeper,
    DefenderMain,
    DefenderAssist,
    /// The ball player.
    AttackerMain,
    AttackerAssist,
}

impl TeamRole {
    pub const ALL: [TeamRole; 5] = [
        TeamRole::Keeper,
        TeamRole::DefenderMain,
        TeamRole::DefenderAssist,
        TeamRole::AttackerMain,
        TeamRole::AttackerAssist,
    ];

    /// The roles filled after the keeper and the ball player, most needed first: with fewer
    /// robots on the field (a red card, a repair) the last ones stay empty.
    pub const FIELD_ORDER: [TeamRole; 3] = [
        TeamRole::DefenderMain,
        TeamRole::AttackerAssist,
        TeamRole::DefenderAssist,
    ];

    pub fn name(self) -> &'static str {
        self.into()
    }

    pub fn tag(self) -> RoleTag {
        match self {
            TeamRole::Keeper => RoleTag::Keeper,
            TeamRole::DefenderMain => RoleTag::DefenderMain,
            TeamRole::DefenderAssist => RoleTag::DefenderAssist,
            TeamRole::AttackerMain => RoleTag::AttackerMain,
            TeamRole::AttackerAssist => RoleTag::AttackerAssist,
        }
    }

    pub fn from_tag(t: RoleTag) -> Option<TeamRole> {
        Some(match t {
            RoleTag::Other => return None,
            RoleTag::Keeper => TeamRole::Keeper,
            RoleTag::DefenderMain => TeamRole::DefenderMain,
            RoleTag::DefenderAssist => TeamRole::DefenderAssist,
            RoleTag::AttackerMain => TeamRole::AttackerMain,
            RoleTag::AttackerAssist => TeamRole::AttackerAssist,
        })
    }

    pub fn index(self) -> usize {
        self as usize
    }
}
