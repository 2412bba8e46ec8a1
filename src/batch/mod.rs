//! Many routes at once: the pairs of a table planned over all cores, one grid per vessel.
//!
//! `plan batch` and `Grid.plan_many` are built on this module: [`read_pairs`] reads a CSV
//! table or JSON lines of pairs (a bad row becomes a row with its error, never a stop),
//! [`profiles`] groups the rows by the vessel they sail (one grid each, built once), and
//! [`plan_each`] plans the pairs of one grid in parallel with rayon, each result in its
//! pair's place ([`plan_each_portfolio`]: each pair through a portfolio's windows).
//!
//! ```no_run
//! use encroute::batch::{plan_each, read_pairs};
//! use encroute::facade::Encroute;
//! use encroute::planner::PlanOptions;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let env = Encroute::builder().chart("US4MD81M.000").build()?;
//! let pairs = read_pairs("pairs.csv".as_ref())?;
//! let ends: Vec<_> = pairs.rows.iter().filter_map(|r| r.pair.as_ref().ok())
//!     .map(|p| (p.from, p.to)).collect();
//! for result in plan_each(&env.target(), &ends, &PlanOptions::default(), &|| ()) {
//!     match result {
//!         Ok(p) => println!("{:.2} NM", p.route.metrics.distance_nm),
//!         Err(e) => println!("{e}"),
//!     }
//! }
//! # Ok(())
//! # }
//! ```

mod pairs;
mod plan;

pub use pairs::{
    ends_from, parse_pairs, read_pairs, Pair, PairRow, Pairs, PairsError, RowVessel,
    OPTIONAL_COLUMNS, REQUIRED_COLUMNS,
};
pub use plan::{plan_each, plan_each_portfolio, Planned, PortfolioPlanned, Target};

use encroute_grid::VesselProfile;

/// The rows of `rows` that can be planned, grouped by their vessel (`base` with each row's
/// own figures): one vessel per group, groups in the order their first row comes, each with
/// the indices of its rows in `rows`, in order.
pub fn profiles(base: &VesselProfile, rows: &[PairRow]) -> Vec<(VesselProfile, Vec<usize>)> {
    let mut groups: Vec<(VesselProfile, Vec<usize>)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let Ok(pair) = &row.pair else { continue };
        let vessel = pair.vessel.apply(base);
        match groups.iter_mut().find(|(v, _)| *v == vessel) {
            Some((_, members)) => members.push(i),
            None => groups.push((vessel, vec![i])),
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_grouped_by_vessel_in_order_of_first_use() {
        let p = parse_pairs(
            b"id,from_lat,from_lon,to_lat,to_lon,draft\n\
              a,1,2,3,4,\n\
              b,1,2,3,4,3\n\
              c,1,2,95,4,\n\
              d,1,2,3,4,2\n\
              e,1,2,3,4,3\n",
            "p.csv",
        )
        .unwrap();
        let base = VesselProfile::new(2.0);
        let groups = profiles(&base, &p.rows);
        let drafts: Vec<(f64, Vec<usize>)> =
            groups.into_iter().map(|(v, m)| (v.draft, m)).collect();
        // "d" gives the base draft explicitly: the same vessel as "a"; "c" cannot be planned.
        assert_eq!(drafts, vec![(2.0, vec![0, 3]), (3.0, vec![1, 4])]);
    }
}
