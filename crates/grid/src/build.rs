//! From charts and a vessel to a finished [`NavGrid`].
//!
//! 1. A [`DangerSet`] per chart lists what is dangerous for the vessel on it (the table in
//!    `dangers.rs`), each danger with its longitude/latitude box; [`build_classified`] takes
//!    sets the caller keeps, [`build_charts`] classifies them for the one build. Only the
//!    dangers whose box may meet the grid (`reach.rs`: exact, two cells and the clearance
//!    of margin) go on, in the order of [`dangers_of`](crate::dangers::dangers_of).
//! 2. The chart cells of all charts are put in scale groups, one per distinct compilation
//!    scale (0 = largest scale). The region and cell size give the frame ([`GridSpec`]); the
//!    memory the build needs is estimated and checked before anything is allocated.
//! 3. The coverage of every chart cell (those polygons that may meet the grid) is rasterised (`coverage.rs`): a grid cell is covered
//!    when the union of all coverage polygons holds its whole closed square (so adjacent and
//!    overlapping cells are seamless), and `coarsest` is the coarsest scale group governing
//!    some part of it (a point is governed by the finest group whose coverage holds it).
//! 4. Every danger is projected once, vertex by vertex, into continuous grid coordinates and
//!    rasterised conservatively (`raster.rs`), one rayon task per danger, into runs of cells.
//!    In a metric frame a straight chart edge (straight in longitude/latitude, as S-57 draws
//!    it) becomes a very slightly curved line; between two vertices a few hundred metres apart
//!    at 39° N the two differ by well under a millimetre, far below any cell size, so the
//!    projected vertices are joined by straight segments.
//! 5. The runs are applied row by row in parallel: a danger of group g applies in a cell when
//!    `g <= coarsest` — wherever its own chart cell governs any part of the square, and always
//!    when it is finer than every cell governing there — and the cell keeps the reason of the
//!    danger highest in the table among those that apply.
//! 6. The operator's keep-out and keep-in zones ([`crate::zones`], `build/zones.rs`) block the
//!    free cells they touch, or that lie within their clearance, or outside the keep-in set,
//!    whatever chart cell governs them.
//! 7. With a hazard clearance, the blocked set is dilated exactly (`clearance.rs`).
//! 8. The 8-neighbour counts (and so the paper's weights) are computed in [`NavGrid`].
//! 9. The rules' costs ([`RuleCosts`]): the area policy's factors (`factors.rs`), the comfort
//!    distance (`comfort.rs`), and the traffic direction of each cell of a traffic separation
//!    scheme's lane or roundabout (`lanes.rs`), all by the governing rule of the dangers.
//! 10. The vessel's turn radius goes with the grid ([`NavGrid::turn_radius`]) for the planner's
//!     wheel-over arcs; it changes no cell.
//!
//! [`build_optimistic`] runs the same steps for a coarse search level, with steps 3 and 4
//! turned round (a cell is blocked only when none of its closed square can be navigable), zones
//! that block only squares wholly and deeply inside a keep-out zone or far from every keep-in
//! zone, and no step 7.

mod apply;
mod factors;
mod quality;
mod reach;
mod runs;
mod sources;
mod zones;

use encroute_s57::Chart;
use rayon::prelude::*;

use crate::costs::RuleCosts;
use crate::coverage;
use crate::danger_set::DangerSet;
use crate::error::GridError;
use crate::lanes;
use crate::navgrid::{cell_metres, NavGrid};
use crate::region::GridSpec;
use crate::vessel::VesselProfile;
use reach::Reach;
use runs::Mode;
use sources::{pick, Job};
pub use sources::{scale_groups, ScaleGroups};

/// Builds the navigability grid of `vessel` on `chart` over the region and cell size of
/// `spec`. The work runs on rayon's global thread pool. The same as [`build_charts`] with
/// this one chart.
///
/// A cell is blocked exactly when its closed square touches a danger of the table in
/// [`crate::dangers`] (area inside or boundary, line, point), is not wholly inside the
/// charts' coverage, or lies within the vessel's hazard clearance of such a cell. Where chart
/// cells overlap, the dangers of the largest-scale cell rule inside its coverage; a danger
/// applies wherever its own chart cell governs any part of a grid cell. Every blocked cell
/// records a [`BlockCause`](crate::BlockCause).
///
/// # Errors
/// - [`GridError::InvalidInput`]: a negative or non-finite vessel length, cell size or box.
/// - [`GridError::NoCoverage`]: no chart cell has an M_COVR coverage polygon.
/// - [`GridError::NoOverlap`]: the box does not overlap the coverage (both extents given).
/// - [`GridError::RegionTooWide`]: a metric grid whose scale error would exceed 0.1 %.
/// - [`GridError::MemoryLimit`]: the grid would need more memory than `spec.memory_limit`.
/// - [`GridError::TooLarge`]: chart cells of 65,535 or more distinct compilation scales.
pub fn build(chart: &Chart, vessel: &VesselProfile, spec: &GridSpec) -> Result<NavGrid, GridError> {
    build_charts(&[chart], vessel, spec)
}

/// Builds the navigability grid of `vessel` on several charts at once, without merging them:
/// each [`Chart`] is usually one decoded cell, and [`Feature::cell`](encroute_s57::Feature)
/// indexes its own chart's cells. The grid is the one [`build`] gives on the same cells
/// opened together into one chart: same blocked cells, same reasons (naming each danger's
/// own cell).
///
/// # Errors
/// As [`build`].
pub fn build_charts(
    charts: &[&Chart],
    vessel: &VesselProfile,
    spec: &GridSpec,
) -> Result<NavGrid, GridError> {
    conservative(charts, None, vessel, spec, true)
}

/// [`build_charts`] on dangers classified beforehand: one [`DangerSet`] per chart, each
/// classified from that chart for a vessel that classifies as `vessel` does (it may differ in
/// hazard clearance). The grid is the one [`build_charts`] gives on the same charts — same
/// blocked cells, same reason in every cell — but a set is classified once and serves many
/// builds (keep it in an `Arc` per chart cell and vessel), and a build looks only at the
/// dangers whose box may meet its grid, so a small window over a large chart costs little
/// more than its own cells.
///
/// The grid's reason list holds only the reasons of dangers that may meet the grid (and
/// "outside the charts' coverage", and the clearance's "within … m of" variants), in the same
/// order as [`build_charts`] gives them.
///
/// # Errors
/// As [`build`], and [`GridError::InvalidInput`] when a set was classified for a vessel that
/// classifies otherwise ([`DangerSet::fits`]), from a chart with another number of features,
/// or names a feature of another class than the chart's.
pub fn build_classified(
    charts: &[(&Chart, &DangerSet)],
    vessel: &VesselProfile,
    spec: &GridSpec,
) -> Result<NavGrid, GridError> {
    let (refs, sets): (Vec<&Chart>, Vec<&DangerSet>) = charts.iter().copied().unzip();
    conservative(&refs, Some(&sets), vessel, spec, true)
}

/// The dangers of `sets`, or of the charts classified now (after the cheap checks of
/// [`Job::new`], so a bad request fails before any classification).
fn classified(
    charts: &[&Chart],
    sets: Option<&[&DangerSet]>,
    vessel: &VesselProfile,
) -> Option<Vec<DangerSet>> {
    match sets {
        Some(_) => None,
        None => Some(
            charts
                .par_iter()
                .map(|c| DangerSet::of_chart(c, vessel))
                .collect(),
        ),
    }
}

/// [`build_classified`] (or [`build_charts`] when `sets` is `None`); `filter` = false
/// rasterises every danger and coverage polygon, as the tests' reference.
pub(crate) fn conservative(
    charts: &[&Chart],
    sets: Option<&[&DangerSet]>,
    vessel: &VesselProfile,
    spec: &GridSpec,
    filter: bool,
) -> Result<NavGrid, GridError> {
    let job = Job::new(charts, vessel, spec, vessel.clearance > 0.0)?;
    let reach = if filter {
        Reach::new(&job.lay, vessel.clearance)
    } else {
        Reach::All
    };
    let owned = classified(charts, sets, vessel);
    let own_refs: Vec<&DangerSet> = owned.iter().flatten().collect();
    let sets = sets.unwrap_or(&own_refs);
    let dangers = pick(charts, sets, vessel, &reach)?;
    let (w, h) = job.size();
    let coarsest = coverage::coarsest(&job.cover_polygons(&reach), w, h);
    let (mut reasons, outside) = sources::reasons(charts, &dangers);
    let runs = runs::rasterise(&job, &dangers, Mode::Conservative);
    drop(dangers);
    drop(owned);
    let zoc = vessel
        .zoc_margin
        .then(|| quality::levels(&job, &reach, &coarsest));
    let mut cells = apply::cells(&runs, &coarsest, zoc.as_deref(), w, outside);
    drop(runs);
    drop(zoc);
    let mut factors = factors::areas(&job, vessel, &reach, &coarsest);
    let lanes = lane_directions(&job, &coarsest);
    drop(coarsest);
    zones::apply(
        &mut cells,
        &mut reasons,
        &vessel.zones,
        &job.lay,
        Mode::Conservative,
    );
    if vessel.clearance > 0.0 {
        apply::dilate(&mut cells, &mut reasons, vessel, &job.lay);
    }
    if vessel.comfort > 0.0 {
        apply::comfort(&cells, &mut factors, vessel, &job.lay);
    }
    let costs = match factors {
        Some(f) => RuleCosts::none().with_factors(f, w, h)?,
        None => RuleCosts::none(),
    };
    NavGrid::from_reason_cells(*job.frame(), w, h, cells, reasons)?
        .with_rule_costs(costs.with_lanes(&lanes, w, h)?)?
        .with_turn_radius(vessel.turn_radius)
}

/// The traffic direction of every cell of a conservative grid (`lanes.rs`), NaN outside the
/// schemes' lanes and roundabouts.
fn lane_directions(job: &Job<'_>, coarsest: &[u16]) -> Vec<f32> {
    let (w, h) = job.size();
    let grid = lanes::LaneGrid {
        frame: job.frame(),
        width: w,
        height: h,
        cell_m: cell_metres(job.frame(), w, h),
    };
    lanes::directions(job.charts, grid, |k, f| job.group_of(k, f), coarsest)
}

/// Builds the grid of an optimistic coarse search level: one that never loses a passage a
/// finer level has.
///
/// A cell is blocked only when no point of its closed square can be navigable:
/// - it lies wholly inside one polygon of an area danger (its centre inside the polygon and
///   none of the polygon's rings touching the square) whose chart cell is at least as fine as
///   the finest cell whose coverage touches the square (so no finer chart can free a part of
///   it), or
/// - no coverage polygon touches it at all.
///
/// Point, line and sounding dangers never block, and there is no hazard-clearance dilation;
/// weights are the paper's, from the blocked count, and reasons as in [`build`]. There are
/// no traffic lanes (no [`RuleCosts`]): a lane only makes moves dearer or forbids them, and a
/// coarse level must never be costlier than the finer one it guides.
///
/// Why no passage is lost: a point that any grid of [`build_charts`] on the same charts
/// leaves free lies in the coverage and in no area danger whose cell is at least as fine as
/// the finest cell governing the point; so a coarse square holding it is free. A continuous
/// safe path therefore passes only through coarse closed squares that hold a safe point, and
/// every such square is free — including where the path crosses a corner, since a corner
/// point belongs to all four closed squares around it, so all four are free and a diagonal
/// move between them cuts no blocked corner.
///
/// # Errors
/// As [`build`].
pub fn build_optimistic(
    charts: &[&Chart],
    vessel: &VesselProfile,
    spec: &GridSpec,
) -> Result<NavGrid, GridError> {
    optimistic(charts, None, vessel, spec, true)
}

/// [`build_optimistic`] on dangers classified beforehand, one [`DangerSet`] per chart (as
/// [`build_classified`]): the same grid, looking only at the dangers and coverage polygons
/// whose box may meet it.
///
/// # Errors
/// As [`build_classified`].
pub fn build_optimistic_classified(
    charts: &[(&Chart, &DangerSet)],
    vessel: &VesselProfile,
    spec: &GridSpec,
) -> Result<NavGrid, GridError> {
    let (refs, sets): (Vec<&Chart>, Vec<&DangerSet>) = charts.iter().copied().unzip();
    optimistic(&refs, Some(&sets), vessel, spec, true)
}

/// [`build_optimistic_classified`] (or [`build_optimistic`] when `sets` is `None`); `filter`
/// as in [`conservative`].
pub(crate) fn optimistic(
    charts: &[&Chart],
    sets: Option<&[&DangerSet]>,
    vessel: &VesselProfile,
    spec: &GridSpec,
    filter: bool,
) -> Result<NavGrid, GridError> {
    let job = Job::new(charts, vessel, spec, false)?;
    let reach = if filter {
        Reach::new(&job.lay, 0.0)
    } else {
        Reach::All
    };
    let owned = classified(charts, sets, vessel);
    let own_refs: Vec<&DangerSet> = owned.iter().flatten().collect();
    let sets = sets.unwrap_or(&own_refs);
    let dangers = pick(charts, sets, vessel, &reach)?;
    let (w, h) = job.size();
    let finest = coverage::finest_touching(&job.cover_polygons(&reach), w, h);
    let (mut reasons, outside) = sources::reasons(charts, &dangers);
    let runs = runs::rasterise(&job, &dangers, Mode::Optimistic);
    drop(dangers);
    drop(owned);
    let mut cells = apply::cells(&runs, &finest, None, w, outside);
    zones::apply(
        &mut cells,
        &mut reasons,
        &vessel.zones,
        &job.lay,
        Mode::Optimistic,
    );
    NavGrid::from_reason_cells(*job.frame(), w, h, cells, reasons)
}

#[cfg(test)]
mod tests {
    use std::sync::OnceLock;

    use super::*;
    use crate::region::GridSpec;
    use encroute_s57::{BBox, LonLat};

    fn open(rel: &str) -> Chart {
        let path = format!("{}/../../tests/data/noaa/{rel}", env!("CARGO_MANIFEST_DIR"));
        // cannot fail: the charts are part of the repository.
        encroute_s57::open(path).expect("chart decodes")
    }

    fn chesapeake() -> &'static Chart {
        static C: OnceLock<Chart> = OnceLock::new();
        C.get_or_init(|| open("US4MD81M/US4MD81M.000"))
    }

    fn alaska() -> &'static [Chart; 2] {
        static C: OnceLock<[Chart; 2]> = OnceLock::new();
        C.get_or_init(|| [open("US5AK5SI/US5AK5SI.000"), open("US5AK5SJ/US5AK5SJ.000")])
    }

    /// The box of the charts' cells.
    fn extent(charts: &[&Chart]) -> BBox {
        BBox::union_all(charts.iter().filter_map(|c| c.bbox()))
            .expect("the charts have coordinates")
    }

    /// Boxes of `size` degrees at fractions of the extent, the last near its west edge.
    fn boxes(e: BBox, size: f64) -> Vec<BBox> {
        [
            (0.5, 0.5),
            (0.23, 0.71),
            (0.8, 0.3),
            (0.37, 0.12),
            (0.6, 0.6),
            (0.45, 0.8),
            (0.02, 0.5),
        ]
        .iter()
        .map(|&(fx, fy)| {
            let w = e.west + fx * e.width() - size / 2.0;
            let s = e.south + fy * e.height() - size / 2.0;
            BBox::new(w, s, w + size, s + size)
        })
        .collect()
    }

    fn same_cells(a: &NavGrid, b: &NavGrid, what: &str) {
        assert_eq!((a.width(), a.height()), (b.width(), b.height()), "{what}");
        assert_eq!(a.frame(), b.frame(), "{what}");
        for i in 0..a.len() {
            assert_eq!(a.is_blocked(i), b.is_blocked(i), "{what}: cell {i}");
            assert_eq!(a.reason(i), b.reason(i), "{what}: cell {i}");
            assert_eq!(
                a.blocked_neighbours(i),
                b.blocked_neighbours(i),
                "{what}: cell {i}"
            );
        }
    }

    /// Every small box, with and without clearance, in metres and degrees: the filtered
    /// build equals the one that rasterises every danger and coverage polygon.
    fn filter_changes_nothing(charts: &[&Chart], size: f64) {
        let (mut left_out, mut built, mut mixed) = (0, 0, 0);
        for clearance in [0.0, 30.0] {
            let vessel = VesselProfile::new(2.0)
                .with_ukc(0.5)
                .with_clearance(clearance);
            let sets: Vec<DangerSet> = charts
                .iter()
                .map(|c| DangerSet::of_chart(c, &vessel))
                .collect();
            let sets: Vec<&DangerSet> = sets.iter().collect();
            for b in boxes(extent(charts), size) {
                for cell in [GridSpec::metres(10.0), GridSpec::degrees(0.0001)] {
                    let spec = cell.with_region(b);
                    let what = format!("{b:?} {spec:?} clearance {clearance}");
                    let Ok(all) = conservative(charts, Some(&sets), &vessel, &spec, false) else {
                        continue;
                    };
                    let some = conservative(charts, Some(&sets), &vessel, &spec, true).unwrap();
                    same_cells(&some, &all, &what);
                    mixed +=
                        usize::from(some.blocked_count() > 0 && some.blocked_count() < some.len());
                    built += 1;
                    left_out += all.reasons().len() - some.reasons().len();
                    let all = optimistic(charts, Some(&sets), &vessel, &spec, false).unwrap();
                    let some = optimistic(charts, Some(&sets), &vessel, &spec, true).unwrap();
                    same_cells(&some, &all, &format!("optimistic {what}"));
                }
            }
        }
        assert!(built >= 24, "{built} builds");
        assert!(
            mixed >= 12,
            "{mixed} boxes with both free and blocked cells"
        );
        assert!(left_out > 0);
    }

    #[test]
    fn leaving_out_far_dangers_changes_no_cell_on_us4md81m() {
        filter_changes_nothing(&[chesapeake()], 0.02);
    }

    #[test]
    fn leaving_out_far_dangers_changes_no_cell_on_the_alaska_pair() {
        let [a, b] = alaska();
        filter_changes_nothing(&[a, b], 0.03);
    }

    #[test]
    fn a_2_km_window_visits_few_of_the_dangers() {
        let chart = chesapeake();
        let vessel = VesselProfile::new(2.0).with_ukc(0.5).with_clearance(30.0);
        let set = DangerSet::of_chart(chart, &vessel);
        let e = extent(&[chart]);
        let LonLat { lon, lat } = e.center();
        let spec =
            GridSpec::metres(10.0).with_bbox(lat - 0.009, lon - 0.0115, lat + 0.009, lon + 0.0115);
        let charts = [chart];
        let job = Job::new(&charts, &vessel, &spec, true).unwrap();
        let reach = Reach::new(&job.lay, vessel.clearance);
        let picked = pick(&charts, &[&set], &vessel, &reach).unwrap();
        let all = pick(&charts, &[&set], &vessel, &Reach::All).unwrap();
        assert_eq!(all.len(), set.len());
        assert!(
            picked.len() * 20 < all.len(),
            "{} of {} dangers visited",
            picked.len(),
            all.len()
        );
        assert!(!picked.is_empty());
    }
}
