//! Legs shorter than [`MIN_LEG_CELLS`] cells merged away where the rules allow (see the
//! [module](super) doc).

use super::shortcut::Input;
use super::MIN_LEG_CELLS;

/// Merges the short legs of the route through the path cells `keep` (indices into the path,
/// the first and last fixed): the two waypoints of a short leg become one cell of the path
/// between them, or one of them is dropped, whenever the new legs pass
/// [`Input::shortcut_ok`]. A short leg stays where no such change does.
pub(super) fn short_legs(input: &Input<'_>, keep: &mut Vec<usize>) {
    let min_len = MIN_LEG_CELLS * input.moves.dx.min(input.moves.dy);
    let mut k = 0;
    while k + 1 < keep.len() {
        let (a, b) = (keep[k], keep[k + 1]);
        let len = input
            .moves
            .dist(input.path[a] as usize, input.path[b] as usize);
        if len >= min_len || !merge_one(input, keep, k) {
            k += 1;
        }
    }
}

/// Tries to remove the short leg `k` of `keep`; `true` when `keep` changed (one waypoint
/// fewer).
fn merge_one(input: &Input<'_>, keep: &mut Vec<usize>, k: usize) -> bool {
    let last = keep.len() - 1;
    let (a, b) = (keep[k], keep[k + 1]);
    let prev = k.checked_sub(1).map(|p| keep[p]);
    let next = keep.get(k + 2).copied();
    // Both ends interior: one cell between them in their place.
    if let (Some(p), Some(n)) = (prev, next) {
        if let Some(c) = (a..=b).find(|&c| input.shortcut_ok(p, c) && input.shortcut_ok(c, n)) {
            keep[k] = c;
            keep.remove(k + 1);
            return true;
        }
    }
    // Else drop one end.
    if let Some(p) = prev.filter(|_| k > 0) {
        if input.shortcut_ok(p, b) {
            keep.remove(k);
            return true;
        }
    }
    if let Some(n) = next.filter(|_| k + 1 < last) {
        if input.shortcut_ok(a, n) {
            keep.remove(k + 1);
            return true;
        }
    }
    false
}
