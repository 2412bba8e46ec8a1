//! encroute-planner.
#![deny(missing_docs)]
