//! How a route is searched: `--algorithm`, `--weights`, `--no-smooth` and `--snap`, shared by
//! `plan route` and `plan batch`.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use encroute::planner::{Algorithm, PlanOptions};

use crate::common::metres;

/// The search options of one route.
#[derive(Debug, Clone, Args)]
pub struct SearchArgs {
    /// The search algorithm.
    #[arg(long, default_value_t = Algorithm::ImprovedAStar, value_parser = algorithm_parser())]
    pub algorithm: Algorithm,
    /// The paper's safety weights on or off (default: on for improved-astar, theta-star and
    /// fast, off for dijkstra and astar). The rules' costs apply either way: a move into a cell
    /// costs its length × the safety weight (1 when off) × the area policy's factor × the
    /// comfort factor × the traffic lane's factor.
    #[arg(long, value_enum, value_name = "on|off")]
    pub weights: Option<OnOff>,
    /// Keep every cell of the search's path instead of smoothing it into few waypoints.
    #[arg(long)]
    pub no_smooth: bool,
    /// Move an endpoint that lies on a danger to the nearest navigable water when it is at
    /// most this many metres away (the output says so).
    #[arg(long, value_name = "METRES", value_parser = metres)]
    pub snap: Option<f64>,
}

/// The `--algorithm` values in the order `--help` lists them, each with its help line; the
/// names and their parsing are the planner's ([`Algorithm::name`], `Algorithm::from_str`).
const ALGORITHMS: [(Algorithm, &str); 5] = [
    (
        Algorithm::ImprovedAStar,
        "The paper's improved A*: safety weights and pilot quantity",
    ),
    (Algorithm::AStar, "A* with the Euclidean heuristic"),
    (Algorithm::Dijkstra, "Dijkstra's algorithm"),
    (
        Algorithm::ThetaStar,
        "Theta*: any-angle search with integrated segment costs",
    ),
    (
        Algorithm::Fast,
        "Fast exact search: the optimal cost of a weighted Dijkstra, pruning symmetric paths in open water",
    ),
];

/// Parses `--algorithm`: one of [`ALGORITHMS`]' names, exactly as written.
fn algorithm_parser() -> impl TypedValueParser<Value = Algorithm> {
    PossibleValuesParser::new(ALGORITHMS.map(|(a, help)| PossibleValue::new(a.name()).help(help)))
        .try_map(|name| name.parse::<Algorithm>().map_err(|e| e.to_string()))
}

/// `--weights` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// On.
    On,
    /// Off.
    Off,
}

impl SearchArgs {
    /// The planner options these arguments describe.
    pub fn options(&self) -> PlanOptions {
        let algorithm = self.algorithm;
        PlanOptions {
            algorithm,
            weights: self
                .weights
                .map_or(algorithm.default_weights(), |w| w == OnOff::On),
            smooth: !self.no_smooth,
            snap: self.snap,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_algorithm_option_offers_every_algorithm_once() {
        let mut listed: Vec<Algorithm> = ALGORITHMS.iter().map(|(a, _)| *a).collect();
        let mut all = Algorithm::ALL.to_vec();
        let key = |a: &Algorithm| a.name();
        listed.sort_by_key(key);
        all.sort_by_key(key);
        assert_eq!(listed, all);
    }
}
