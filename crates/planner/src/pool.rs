//! Search buffers kept between routes: a caller planning many routes on one grid from several
//! threads (the Python bindings, `plan serve`) takes a planner's buffers from the pool and
//! gives them back, instead of allocating and clearing 12–14 bytes per cell for each route
//! (more than a fast search on open water costs).

use std::sync::Mutex;

use encroute_grid::NavGrid;

use crate::{Planner, SearchSpace};

/// At most `keep` search buffers, shared between threads.
#[derive(Debug)]
pub struct SpacePool {
    keep: usize,
    spaces: Mutex<Vec<SearchSpace>>,
}

impl SpacePool {
    /// A pool keeping at most `keep` buffers (one per thread that plans at once is enough).
    pub fn new(keep: usize) -> Self {
        Self {
            keep,
            spaces: Mutex::new(Vec::new()),
        }
    }

    /// A planner on `grid` with buffers from the pool (new ones when it is empty).
    pub fn planner<'g>(&self, grid: &'g NavGrid) -> Planner<'g> {
        let space = self
            .spaces
            .lock()
            .ok()
            .and_then(|mut s| s.pop())
            .unwrap_or_default();
        Planner::new(grid).with_space(space)
    }

    /// Gives `planner`'s buffers back, keeping at most `keep`.
    pub fn give_back(&self, planner: Planner<'_>) {
        if let Ok(mut s) = self.spaces.lock() {
            if s.len() < self.keep {
                s.push(planner.into_space());
            }
        }
    }

    /// Buffers held now.
    pub fn len(&self) -> usize {
        self.spaces.lock().map_or(0, |s| s.len())
    }

    /// True when no buffer is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PlanOptions;
    use encroute_grid::Frame;
    use encroute_s57::LonLat;

    #[test]
    fn buffers_come_back_and_routes_stay_the_same() {
        let frame = Frame::Degrees {
            west: 0.0,
            north: 1.0,
            dlon: 0.01,
            dlat: 0.01,
        };
        let grid = NavGrid::from_mask(frame, 50, 50, &[false; 2500]).unwrap();
        let pool = SpacePool::new(1);
        let (a, b) = (LonLat::new(0.005, 0.995), LonLat::new(0.455, 0.555));
        let mut p = pool.planner(&grid);
        let first = p.plan(a, b, &PlanOptions::default()).unwrap();
        pool.give_back(p);
        assert_eq!(pool.len(), 1);
        let mut p = pool.planner(&grid);
        assert!(pool.is_empty());
        let again = p.plan(a, b, &PlanOptions::default()).unwrap();
        assert_eq!(first.waypoints, again.waypoints);
        pool.give_back(p);
        pool.give_back(pool.planner(&grid));
        assert_eq!(pool.len(), 1);
    }
}
