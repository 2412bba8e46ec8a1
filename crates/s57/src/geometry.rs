//! Geometry assembly from the vector topology of one cell.
//!
//! (Being written: the assembly itself lands with the geometry work; until then every
//! feature's geometry is [`Geometry::None`].)

use crate::model::{Geometry, Severity};
use crate::records::{CellRecords, FeatureRecord};

/// A problem met while assembling one feature's geometry; the caller adds the file and record.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryIssue {
    /// How serious it is.
    pub severity: Severity,
    /// The field it concerns (e.g. `FSPT`, `VRPT`, `SG2D`).
    pub field: &'static str,
    /// One sentence saying what was wrong.
    pub message: String,
}

/// Assembles the WGS-84 geometry of `feature` from the vector records of `cell` (updates
/// already applied). Problems are pushed to `issues`; the geometry returned is as much as
/// could be assembled.
pub fn assemble(
    cell: &CellRecords,
    feature: &FeatureRecord,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    let _ = (cell, feature, issues);
    Geometry::None
}
