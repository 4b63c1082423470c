//! Tests of the reachability analysis: the projection of the rows and the grid.

use super::*;

#[test]
fn projection_of_a_box() {
    // 0 ≤ u ≤ 1, x ≤ 2 - u  → x ∈ [0, 2]
    let rows = [
        Row {
            alpha: 1.0,
            beta: 0.0,
            gamma: 1.0,
        },
        Row {
            alpha: -1.0,
            beta: 0.0,
            gamma: 0.0,
        },
        Row {
            alpha: 1.0,
            beta: 1.0,
            gamma: 2.0,
        },
    ];
    let (mut up, mut down) = (Vec::new(), Vec::new());
    let (lo, hi) = project(rows.into_iter(), 10.0, &mut up, &mut down).unwrap();
    assert_eq!((lo, hi), (0.0, 2.0));
}

#[test]
fn grid_contains_every_knot() {
    let g = grid_of(&[0.0, 0.5, 1.0], 5);
    assert_eq!(g.len(), 7);
    assert_eq!((g[0], g[3], g[6]), (0.0, 0.5, 1.0));
    assert!(
        g.windows(2)
            .all(|w| (w[1] - w[0] - 1.0 / 6.0).abs() < 1e-12)
    );
}
