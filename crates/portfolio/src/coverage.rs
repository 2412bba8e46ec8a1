//! Which cell's data decides a position: point-in-polygon on the cells' CATCOV 1 coverage.

use encroute_s57::{LonLat, Polygon};

/// True when `p` lies in the closed polygon (inside its exterior, not strictly inside a hole).
pub fn polygon_contains(poly: &Polygon, p: LonLat) -> bool {
    ring_contains(&poly.exterior, p) != Inside::No
        && poly
            .holes
            .iter()
            .all(|h| ring_contains(h, p) != Inside::Yes)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Inside {
    Yes,
    No,
    OnBoundary,
}

/// Crossing-number test with the boundary counted separately (closed ring, first == last).
fn ring_contains(ring: &[LonLat], p: LonLat) -> Inside {
    let mut inside = false;
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        if on_segment(a, b, p) {
            return Inside::OnBoundary;
        }
        if (a.lat > p.lat) != (b.lat > p.lat) {
            let x = a.lon + (p.lat - a.lat) / (b.lat - a.lat) * (b.lon - a.lon);
            if p.lon < x {
                inside = !inside;
            }
        }
    }
    if inside {
        Inside::Yes
    } else {
        Inside::No
    }
}

fn on_segment(a: LonLat, b: LonLat, p: LonLat) -> bool {
    let cross = (b.lon - a.lon) * (p.lat - a.lat) - (b.lat - a.lat) * (p.lon - a.lon);
    cross == 0.0
        && p.lon >= a.lon.min(b.lon)
        && p.lon <= a.lon.max(b.lon)
        && p.lat >= a.lat.min(b.lat)
        && p.lat <= a.lat.max(b.lat)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(pts: &[(f64, f64)]) -> Vec<LonLat> {
        pts.iter().map(|&(x, y)| LonLat::new(x, y)).collect()
    }

    #[test]
    fn holes_and_edges() {
        let poly = Polygon {
            exterior: ring(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0), (0.0, 0.0)]),
            holes: vec![ring(&[
                (1.0, 1.0),
                (1.0, 2.0),
                (2.0, 2.0),
                (2.0, 1.0),
                (1.0, 1.0),
            ])],
        };
        assert!(polygon_contains(&poly, LonLat::new(3.0, 3.0)));
        assert!(
            !polygon_contains(&poly, LonLat::new(1.5, 1.5)),
            "in the hole"
        );
        assert!(
            polygon_contains(&poly, LonLat::new(1.0, 1.5)),
            "on the hole's edge"
        );
        assert!(
            polygon_contains(&poly, LonLat::new(4.0, 2.0)),
            "on the edge"
        );
        assert!(!polygon_contains(&poly, LonLat::new(4.1, 2.0)));
    }
}
