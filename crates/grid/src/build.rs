//! From charts and a vessel to a finished [`NavGrid`].
//!
//! 1. [`dangers_of`](crate::dangers::dangers_of) lists what is dangerous for the vessel on
//!    every chart given (the table in `dangers.rs`), each danger knowing its chart.
//! 2. The chart cells of all charts are put in scale groups, one per distinct compilation
//!    scale (0 = largest scale). The region and cell size give the frame ([`GridSpec`]); the
//!    memory the build needs is estimated and checked before anything is allocated.
//! 3. The coverage of every chart cell is rasterised (`coverage.rs`): a grid cell is covered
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
//! 6. With a hazard clearance, the blocked set is dilated exactly (`clearance.rs`).
//! 7. The 8-neighbour counts (and so the paper's weights) are computed in [`NavGrid`].
//!
//! [`build_optimistic`] runs the same steps for a coarse search level, with steps 3 and 4
//! turned round (a cell is blocked only when none of its closed square can be navigable) and
//! no step 6.

mod apply;
mod runs;
mod sources;

use encroute_s57::Chart;

use crate::coverage;
use crate::dangers::dangers_of;
use crate::error::GridError;
use crate::navgrid::NavGrid;
use crate::region::GridSpec;
use crate::vessel::VesselProfile;
use runs::Mode;
use sources::Job;

/// Builds the navigability grid of `vessel` on `chart` over the region and cell size of
/// `spec`. The work runs on rayon's global thread pool. The same as [`build_charts`] with
/// this one chart.
///
/// A cell is blocked exactly when its closed square touches a danger of the table in
/// [`crate::dangers`] (area inside or boundary, line, point), is not wholly inside the
/// charts' coverage, or lies within the vessel's hazard clearance of such a cell. Where chart
/// cells overlap, the dangers of the largest-scale cell rule inside its coverage; a danger
/// applies wherever its own chart cell governs any part of a grid cell. Every blocked cell
/// records a [`BlockReason`](crate::BlockReason).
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
    let job = Job::new(charts, vessel, spec, vessel.clearance > 0.0)?;
    let (w, h) = job.size();
    let coarsest = coverage::coarsest(&job.cover_polygons(), w, h);
    let dangers = dangers_of(charts, vessel);
    let (mut reasons, outside) = sources::reasons(charts, &dangers);
    let runs = runs::rasterise(&job, &dangers, Mode::Conservative);
    drop(dangers);
    let mut cells = apply::cells(&runs, &coarsest, w, outside);
    drop(runs);
    drop(coarsest);
    if vessel.clearance > 0.0 {
        apply::dilate(&mut cells, &mut reasons, vessel, &job.lay);
    }
    NavGrid::from_reason_cells(*job.frame(), w, h, cells, reasons)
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
/// weights are the paper's, from the blocked count, and reasons as in [`build`].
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
    let job = Job::new(charts, vessel, spec, false)?;
    let (w, h) = job.size();
    let finest = coverage::finest_touching(&job.cover_polygons(), w, h);
    let dangers = dangers_of(charts, vessel);
    let (reasons, outside) = sources::reasons(charts, &dangers);
    let runs = runs::rasterise(&job, &dangers, Mode::Optimistic);
    drop(dangers);
    let cells = apply::cells(&runs, &finest, w, outside);
    NavGrid::from_reason_cells(*job.frame(), w, h, cells, reasons)
}
