//! Tiles drawn recently, kept so that panning back and forth draws nothing twice: a bounded
//! map from a tile's key to its PNG bytes, the least recently used dropped first.

use std::collections::HashMap;
use std::sync::Mutex;

use axum::body::Bytes;

/// What a tile is of: the chart shaded for a safety depth, or a grid's overlay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TileKey {
    /// The chart for the safety depth whose bits are given, at `z/x/y`.
    Chart(u64, u8, u32, u32),
    /// A grid's overlay (grid key, `z/x/y`).
    Grid(crate::request::GridKey, u8, u32, u32),
}

/// A tile's PNG bytes and when it was last used (the cache's clock).
type Held = (u64, Bytes);

/// The cache, holding at most `capacity` tiles.
#[derive(Debug)]
pub struct TileCache {
    capacity: usize,
    inner: Mutex<(u64, HashMap<TileKey, Held>)>,
}

impl TileCache {
    /// A cache of at most `capacity` tiles.
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity: capacity.max(1),
            inner: Mutex::new((0, HashMap::new())),
        }
    }

    /// The tile, if cached.
    pub fn get(&self, key: &TileKey) -> Option<Bytes> {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let (clock, map) = &mut *guard;
        *clock += 1;
        let now = *clock;
        map.get_mut(key).map(|(used, png)| {
            *used = now;
            png.clone()
        })
    }

    /// Keeps `png` for `key`, dropping the least recently used eighth when full.
    pub fn put(&self, key: TileKey, png: Bytes) {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let (clock, map) = &mut *guard;
        *clock += 1;
        if map.len() >= self.capacity {
            let mut ages: Vec<u64> = map.values().map(|(u, _)| *u).collect();
            let cut = ages.len() / 8;
            ages.select_nth_unstable(cut);
            let limit = ages[cut];
            map.retain(|_, (u, _)| *u > limit);
        }
        map.insert(key, (*clock, png));
    }

    /// Tiles held.
    pub fn len(&self) -> usize {
        self.inner.lock().map_or(0, |g| g.1.len())
    }

    /// True when no tile is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cache_stays_bounded_and_keeps_the_recent_tiles() {
        let c = TileCache::new(16);
        for i in 0..100u32 {
            c.put(TileKey::Chart(0, 5, i, 0), Bytes::from(vec![i as u8]));
            assert!(c.len() <= 16);
        }
        assert_eq!(c.get(&TileKey::Chart(0, 5, 99, 0)).unwrap()[0], 99);
        assert!(c.get(&TileKey::Chart(0, 5, 0, 0)).is_none());
    }
}
