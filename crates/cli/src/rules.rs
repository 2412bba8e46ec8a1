//! The rules a route follows beyond depth and dangers: the area policy's overrides, the
//! zone-of-confidence margin and the comfort distance (`--avoid`, `--allow`, `--prefer`,
//! `--zoc-margin`, `--comfort`).

use clap::Args;
use encroute::grid::{AreaPolicy, AreaSelector, VesselProfile};
use encroute::s57::ObjectClass;

use crate::common::metres;

/// The area policy and the other rules of the route.
#[derive(Debug, Clone, Args)]
pub struct RulesArgs {
    /// Keep out of these areas as well: S-57 class acronyms or RESTRN values, comma-separated
    /// (e.g. --avoid CBLARE,ACHARE,RESTRN=8). The defaults already keep out of marine farms,
    /// production areas, separation zones and lines, and of RESTRN 7 and 14 on every class.
    #[arg(long, value_name = "CLASS|RESTRN=N,…", value_delimiter = ',', value_parser = selector)]
    pub avoid: Vec<AreaSelector>,
    /// Let the route through these areas as through open water (e.g. --allow MIPARE or
    /// --allow RESTRN=7); allowing a class leaves a blocking RESTRN of it in force.
    #[arg(long, value_name = "CLASS|RESTRN=N,…", value_delimiter = ',', value_parser = selector)]
    pub allow: Vec<AreaSelector>,
    /// Prefer these charted routes (cost × 0.9): FAIRWY, RECTRC, RCRTCL, RCTLPT, DWRTPT,
    /// DWRTCL, TWRTPT, or `routes` for all of them.
    #[arg(long, value_name = "CLASS,…|routes", value_delimiter = ',', value_parser = preferable)]
    pub prefer: Vec<Preferred>,
    /// Raise the safety depth in each area of data quality (M_QUAL) by the depth uncertainty
    /// of its zone of confidence (CATZOC A1 0.5 m + 1 %, A2 and B 1 m + 2 %, C 2 m + 5 %, D and
    /// unassessed 2.5 m + 10 %).
    #[arg(long)]
    pub zoc_margin: bool,
    /// Comfort distance in metres: beyond the hazard clearance, cells nearer than this to a
    /// danger cost more (up to twice next to it), so routes keep to the middle of wide
    /// channels.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = 0.0)]
    pub comfort: f64,
}

/// What `--prefer` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preferred {
    /// One class.
    Class(ObjectClass),
    /// Every charted route class.
    Routes,
}

fn selector(s: &str) -> Result<AreaSelector, String> {
    s.parse::<AreaSelector>().map_err(|e| e.to_string())
}

fn preferable(s: &str) -> Result<Preferred, String> {
    if s.trim().eq_ignore_ascii_case("routes") {
        return Ok(Preferred::Routes);
    }
    match selector(s)? {
        AreaSelector::Class(c) => AreaPolicy::new()
            .prefer(c)
            .map(|_| Preferred::Class(c))
            .map_err(|e| e.to_string()),
        AreaSelector::Restrn(_) => Err(format!(
            "'{s}' cannot be preferred: only the charted routes can ({})",
            encroute::grid::policy::preferable()
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

impl RulesArgs {
    /// `vessel` with these rules.
    pub fn apply(&self, vessel: VesselProfile) -> VesselProfile {
        let mut areas = AreaPolicy::new();
        for &s in &self.avoid {
            areas = areas.avoid(s);
        }
        for &s in &self.allow {
            areas = areas.allow(s);
        }
        for &p in &self.prefer {
            areas = match p {
                Preferred::Routes => areas.prefer_routes(),
                // cannot fail: the parser took only classes that can be preferred.
                Preferred::Class(c) => areas.clone().prefer(c).unwrap_or(areas),
            };
        }
        let mut v = vessel.with_areas(areas).with_comfort(self.comfort);
        v.zoc_margin = self.zoc_margin;
        v
    }
}
