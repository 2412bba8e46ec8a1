//! The vessel a grid is built for: how deep it goes, how tall it is, how far it keeps from
//! dangers, which restricted areas it respects and the zones its operator keeps it out of or
//! in.

use crate::error::{InputKind, VesselLength};
use crate::policy::AreaPolicy;
use crate::zones::{Zone, ZoneKind, Zones};

/// The vessel: draft, clearances and the rules it sails by. All lengths are metres.
#[derive(Debug, Clone, PartialEq)]
pub struct VesselProfile {
    /// Maximum draft, metres (≥ 0).
    pub draft: f64,
    /// Under-keel clearance kept on top of the draft, metres (≥ 0).
    pub ukc: f64,
    /// How far to stay from any danger, metres (≥ 0): the blocked set is dilated by this
    /// radius (exact Euclidean distance between closed cell squares).
    pub clearance: f64,
    /// Whether a depth the chart does not give (DEPARE without DRVAL1, a wreck without VALSOU)
    /// counts as dangerous. Default `true`.
    pub unknown_depth_dangerous: bool,
    /// Height of the vessel's highest point above the waterline, metres; bridges and overhead
    /// cables or pipelines with a smaller (or unknown) vertical clearance block. `None`: ignore
    /// overhead obstructions.
    pub air_draft: Option<f64>,
    /// Which areas of special conditions block and which cost more
    /// ([`policy`](crate::policy)).
    pub areas: AreaPolicy,
    /// Whether the safety depth is raised, in each area of the chart's data quality (M_QUAL),
    /// by the depth uncertainty of its zone of confidence (CATZOC; see [`crate::zoc`]).
    /// Default `false`.
    pub zoc_margin: bool,
    /// Comfort distance, metres (≥ 0; 0 = none): beyond the hazard clearance, a cell's cost
    /// grows smoothly as its distance to the nearest blocked cell falls below this
    /// ([`crate::comfort`]).
    pub comfort: f64,
    /// The operator's keep-out and keep-in zones ([`crate::zones`]); none by default.
    pub zones: Zones,
    /// Turn radius, metres (≥ 0; 0 = none, the default): the radius of the wheel-over arc the
    /// vessel sails at each waypoint instead of the corner. The grid it builds carries it
    /// ([`NavGrid::turn_radius`](crate::NavGrid::turn_radius)) and the planner keeps every
    /// arc of a smoothed route in free water (`encroute_planner::turns`); it does not change
    /// which cells are free.
    pub turn_radius: f64,
}

impl Default for VesselProfile {
    /// A small USV: draft 1 m, no under-keel clearance, no hazard clearance, unknown depth
    /// dangerous, no air draft, the default area policy.
    fn default() -> Self {
        Self::new(1.0)
    }
}

impl VesselProfile {
    /// A vessel of the given draft (metres) with the defaults of [`Default`].
    pub fn new(draft: f64) -> Self {
        Self {
            draft,
            ukc: 0.0,
            clearance: 0.0,
            unknown_depth_dangerous: true,
            air_draft: None,
            areas: AreaPolicy::new(),
            zoc_margin: false,
            comfort: 0.0,
            zones: Zones::default(),
            turn_radius: 0.0,
        }
    }

    /// The same vessel with an under-keel clearance (metres).
    pub fn with_ukc(mut self, ukc: f64) -> Self {
        self.ukc = ukc;
        self
    }

    /// The same vessel with a hazard clearance (metres).
    pub fn with_clearance(mut self, clearance: f64) -> Self {
        self.clearance = clearance;
        self
    }

    /// The same vessel with an air draft (metres).
    pub fn with_air_draft(mut self, air_draft: f64) -> Self {
        self.air_draft = Some(air_draft);
        self
    }

    /// The same vessel with one more keep-out zone ([`Zones::avoid`]).
    pub fn with_keep_out(mut self, zone: Zone) -> Self {
        self.zones.avoid.push(zone);
        self
    }

    /// The same vessel with one more keep-in zone ([`Zones::within`]).
    pub fn with_keep_in(mut self, zone: Zone) -> Self {
        self.zones.within.push(zone);
        self
    }

    /// The same vessel with this area policy.
    pub fn with_areas(mut self, areas: AreaPolicy) -> Self {
        self.areas = areas;
        self
    }

    /// The same vessel keeping the zone-of-confidence margin.
    pub fn with_zoc_margin(mut self) -> Self {
        self.zoc_margin = true;
        self
    }

    /// The same vessel with a comfort distance (metres).
    pub fn with_comfort(mut self, comfort: f64) -> Self {
        self.comfort = comfort;
        self
    }

    /// The same vessel with a turn radius (metres; see [`turn_radius`](Self::turn_radius)).
    pub fn with_turn_radius(mut self, turn_radius: f64) -> Self {
        self.turn_radius = turn_radius;
        self
    }

    /// The safety depth: draft + under-keel clearance, metres. Water shallower than this is
    /// dangerous.
    pub fn safety_depth(&self) -> f64 {
        self.draft + self.ukc
    }

    /// Checks that every length is finite, not negative and at most its bound
    /// ([`VesselLength::max`](crate::VesselLength::max)), and every zone usable
    /// ([`Zone::check`]).
    ///
    /// # Errors
    /// The first length out of its range, or the first zone with a problem
    /// ([`InputKind::Zone`], naming it); its `Display` is one sentence.
    pub fn validate(&self) -> Result<(), InputKind> {
        let lengths = [
            (VesselLength::Draft, Some(self.draft)),
            (VesselLength::UnderKeelClearance, Some(self.ukc)),
            (VesselLength::HazardClearance, Some(self.clearance)),
            (VesselLength::AirDraft, self.air_draft),
            (VesselLength::Comfort, Some(self.comfort)),
            (VesselLength::TurnRadius, Some(self.turn_radius)),
        ];
        for (length, v) in lengths {
            if let Some(value) = v {
                if !(value.is_finite() && (0.0..=length.max()).contains(&value)) {
                    return Err(InputKind::VesselLength { length, value });
                }
            }
        }
        let kinds = [
            (ZoneKind::KeepOut, &self.zones.avoid),
            (ZoneKind::KeepIn, &self.zones.within),
        ];
        for (kind, zones) in kinds {
            for zone in zones {
                zone.check().map_err(|problem| InputKind::Zone {
                    kind,
                    name: zone.name.clone(),
                    problem,
                })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safety_depth_adds_ukc_and_bad_lengths_are_refused() {
        let v = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(20.0);
        assert_eq!(v.safety_depth(), 3.0);
        assert!(v.validate().is_ok());
        assert!(VesselProfile::new(-1.0).validate().is_err());
        assert!(VesselProfile::new(1.0)
            .with_air_draft(f64::NAN)
            .validate()
            .is_err());
        assert!(VesselProfile::default().unknown_depth_dangerous);
        assert_eq!(VesselProfile::default().turn_radius, 0.0);
        assert!(VesselProfile::new(1.0)
            .with_turn_radius(-5.0)
            .validate()
            .is_err());
        // Each length has its bound: at it passes, beyond it the sentence gives the range.
        assert!(VesselProfile::new(30.0)
            .with_comfort(10_000.0)
            .validate()
            .is_ok());
        assert_eq!(
            VesselProfile::new(2.0)
                .with_comfort(1e308)
                .validate()
                .unwrap_err()
                .to_string(),
            "the comfort distance must be a number of metres from 0 to 10000, not 1e308"
        );
        assert_eq!(
            VesselProfile::new(2.0)
                .with_air_draft(250.0)
                .validate()
                .unwrap_err()
                .to_string(),
            "the air draft must be a number of metres from 0 to 200, not 250"
        );
    }
}
