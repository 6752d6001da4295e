//! Every enum a person reads by name (in JSON, the status, the view, the command line) is named
//! once, by strum from its variant names; serde's spelling of the same enums must agree, which
//! this checks for each of them.

#[cfg(test)]
mod tests {
    use serde::Serialize;
    use strum::VariantArray;

    use crate::config::Planner;
    use crate::lab::{FailureClass, PushFate};
    use crate::play::PushState;
    use crate::strategy::{BallSkill, TeamRole};

    fn serde_name(v: impl Serialize) -> String {
        serde_json::to_value(v)
            .unwrap()
            .as_str()
            .unwrap()
            .to_owned()
    }

    #[test]
    fn serde_spells_every_name_as_strum_does() {
        for r in TeamRole::ALL {
            assert_eq!(serde_name(r), r.name());
        }
        for s in BallSkill::VARIANTS {
            assert_eq!(serde_name(s), s.name());
        }
        for s in PushState::VARIANTS {
            assert_eq!(serde_name(s), s.name());
            assert_eq!(PushState::from_u8(*s as u8), Some(*s));
        }
        for c in FailureClass::VARIANTS {
            assert_eq!(serde_name(c), c.name());
        }
        for p in Planner::VARIANTS {
            assert_eq!(serde_name(p), p.name());
            let clap = clap::ValueEnum::to_possible_value(p).unwrap();
            assert_eq!(clap.get_name(), p.name());
        }
        assert_eq!(Planner::Report2014Fixed.name(), "report2014-fixed");
        // The fates are counted under their names (a map's keys).
        assert_eq!(PushFate::PushedOut.name(), "pushed_out");
        assert_eq!(TeamRole::AttackerMain.tag(), {
            let tag: crate::proto::team::RoleTag =
                serde_json::from_value(serde_json::json!("attacker_main")).unwrap();
            tag
        });
    }
}
