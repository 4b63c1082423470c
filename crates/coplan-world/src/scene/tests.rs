//! Tests of the collision scene: pairs, guard layers, clearance and the first collision.

use super::*;
use crate::geometry::Geometry;
use nalgebra::Vector3;

fn cube(edge_m: f64) -> Vec<Solid> {
    vec![Solid {
        body_from_shape: Pose::identity(),
        geometry: Geometry::Box {
            half_extents_m: Vector3::repeat(edge_m / 2.0),
        },
    }]
}

#[test]
fn names_the_colliding_pair_and_respects_inflation_rules() {
    let mut b = SceneBuilder::new(0.01).unwrap();
    let table = b
        .add_body(
            "Tisch",
            &cube(1.0),
            false,
            Mobility::Fixed {
                world_from_body: Pose::identity(),
            },
        )
        .unwrap();
    let link = b
        .add_body("Puma_1/link3", &cube(0.1), true, Mobility::Moving)
        .unwrap();
    let obj = b
        .add_body("Block", &cube(0.1), true, Mobility::Moving)
        .unwrap();
    let scene = b.build();
    let mut pl = scene.placement();
    // link 5 mm above the table: inside its guard layer (10 mm), obstacle not inflated
    pl.set(link, Pose::translation(0.0, 0.0, 0.5 + 0.05 + 0.005));
    pl.set(obj, Pose::translation(5.0, 0.0, 0.0));
    let hit = scene.first_collision_named(&mut pl).unwrap();
    assert_eq!((&*hit.a, &*hit.b), ("Tisch", "Puma_1/link3"));
    // 15 mm above: free (only the link is inflated)
    pl.set(link, Pose::translation(0.0, 0.0, 0.5 + 0.05 + 0.015));
    assert_eq!(scene.first_collision(&mut pl), None);
    // two inflated bodies 15 mm apart collide (2 · d_schutz = 20 mm)
    pl.set(obj, Pose::translation(0.0, 0.1 + 0.015, 0.5 + 0.05 + 0.015));
    assert_eq!(scene.first_collision(&mut pl), Some((link, obj)));
    let c = scene.clearance(&mut pl).unwrap();
    assert!((c.distance_m - 0.015).abs() < 1e-9, "{c:?}");
    assert!((c.margin_m + 0.005).abs() < 1e-9);
    let _ = table;
}

/// Queries in a row on one placement (moving shapes updated per query,
/// fixed ones placed once): each first collision agrees with a fresh
/// placement's and with `all_collisions`, and setting a fixed body
/// changes nothing.
#[test]
fn successive_queries_see_every_move() {
    let mut b = SceneBuilder::new(0.01).unwrap();
    let wall = b
        .add_body(
            "Wand",
            &cube(1.0),
            false,
            Mobility::Fixed {
                world_from_body: Pose::translation(2.0, 0.0, 0.0),
            },
        )
        .unwrap();
    let arm = b
        .add_body("Puma_1/link3", &cube(0.2), true, Mobility::Moving)
        .unwrap();
    let obj = b
        .add_body("Block", &cube(0.2), true, Mobility::Moving)
        .unwrap();
    let scene = b.build();
    let mut reused = scene.placement();
    let mut hits = 0;
    for k in 0..200 {
        let x = (k as f64 * 0.37).sin() * 2.5;
        let y = (k as f64 * 0.11).cos() * 0.6;
        let poses = [
            (arm, Pose::translation(x, y, 0.0)),
            (obj, Pose::translation(2.0 - x, 0.0, y)),
        ];
        let mut fresh = scene.placement();
        for (body, pose) in poses {
            reused.set(body, pose);
            fresh.set(body, pose);
        }
        // A fixed body does not move.
        reused.set(wall, Pose::translation(-9.0, 0.0, 0.0));
        let a = scene.first_collision(&mut reused);
        let f = scene.first_collision(&mut fresh);
        // The reused placement tests the last colliding pair first, so
        // with several colliding pairs it may name another one.
        assert_eq!(a.is_some(), f.is_some(), "query {k}");
        let mut all = Vec::new();
        scene.all_collisions(&mut reused, &mut all);
        assert_eq!(a.is_some(), !all.is_empty(), "query {k}");
        assert!(a.is_none_or(|pair| all.contains(&pair)), "query {k}");
        assert!(f.is_none_or(|pair| all.first() == Some(&pair)), "query {k}");
        hits += usize::from(a.is_some());
    }
    assert!(hits > 20 && hits < 180, "{hits}");
}

/// The pair that collided last is tested first: with two colliding
/// pairs the query names the one that collided before, and it still
/// finds the other when the first is free.
#[test]
fn the_last_colliding_pair_is_tested_first() {
    let mut b = SceneBuilder::new(0.01).unwrap();
    let fixed = |x: f64| Mobility::Fixed {
        world_from_body: Pose::translation(x, 0.0, 0.0),
    };
    let left = b.add_body("Links", &cube(1.0), false, fixed(-1.0)).unwrap();
    let right = b.add_body("Rechts", &cube(1.0), false, fixed(1.0)).unwrap();
    let block = b
        .add_body("Block", &cube(0.2), true, Mobility::Moving)
        .unwrap();
    let rod = b
        .add_body("Stange", &cube(0.2), true, Mobility::Moving)
        .unwrap();
    let scene = b.build();
    let mut pl = scene.placement();
    let far = Pose::translation(0.0, 5.0, 0.0);
    // Only Rechts–Block collides.
    pl.set(block, Pose::translation(0.55, 0.0, 0.0));
    pl.set(rod, far);
    assert_eq!(scene.first_collision(&mut pl), Some((right, block)));
    // Both Links–Stange (first in scene order) and Rechts–Block collide:
    // the last hit is named; a fresh placement names scene order.
    pl.set(rod, Pose::translation(-0.55, 0.0, 0.0));
    assert_eq!(scene.first_collision(&mut pl), Some((right, block)));
    let mut fresh = scene.placement();
    fresh.set(block, Pose::translation(0.55, 0.0, 0.0));
    fresh.set(rod, Pose::translation(-0.55, 0.0, 0.0));
    assert_eq!(scene.first_collision(&mut fresh), Some((left, rod)));
    // The block moves away: the other pair is found and becomes the hint.
    pl.set(block, far);
    assert_eq!(scene.first_collision(&mut pl), Some((left, rod)));
    pl.set(block, Pose::translation(0.55, 0.0, 0.0));
    assert_eq!(scene.first_collision(&mut pl), Some((left, rod)));
    // Nothing collides.
    pl.set(block, far);
    pl.set(rod, Pose::translation(0.0, -5.0, 0.0));
    assert_eq!(scene.first_collision(&mut pl), None);
}

#[test]
fn allowed_pairs_are_skipped() {
    let mut b = SceneBuilder::new(0.0).unwrap();
    let a = b.add_body("a", &cube(1.0), true, Mobility::Moving).unwrap();
    let c = b.add_body("c", &cube(1.0), true, Mobility::Moving).unwrap();
    b.allow(c, a);
    let scene = b.build();
    assert_eq!(scene.pair_count(), 0);
    assert_eq!(scene.first_collision(&mut scene.placement()), None);
}

fn solid(geometry: Geometry) -> Vec<Solid> {
    vec![Solid {
        body_from_shape: Pose::identity(),
        geometry,
    }]
}

fn pose(v: [f64; 6]) -> Pose {
    crate::pose::pose_from_dofs(&v)
}

/// A scene of a long inflated rod and one other moving body: a box
/// (`other` 0), a cylinder (1) or a ball (otherwise).
fn rod_and(other: usize) -> (CollisionScene, BodyId, BodyId) {
    let mut builder = SceneBuilder::new(0.01).unwrap();
    let rod = builder
        .add_body(
            "Stange",
            &solid(Geometry::Cylinder {
                radius_m: 0.026,
                length_m: 2.0,
            }),
            true,
            Mobility::Moving,
        )
        .unwrap();
    let geometry = match other {
        0 => Geometry::Box {
            half_extents_m: Vector3::new(0.35, 0.075, 0.06),
        },
        1 => Geometry::Cylinder {
            radius_m: 0.18,
            length_m: 0.8,
        },
        _ => Geometry::Sphere { radius_m: 0.05 },
    };
    let body = builder
        .add_body("other", &solid(geometry), false, Mobility::Moving)
        .unwrap();
    (builder.build(), rod, body)
}

/// Proptest's coordinates in [-1, 1] as a pose: metres, and angles
/// over ±3 rad.
fn scale(v: [f64; 6]) -> [f64; 6] {
    [v[0], v[1], v[2], 3.0 * v[3], 3.0 * v[4], 3.0 * v[5]]
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

    /// The bounding prefilters (spheres, and the exact sphere-to-box and
    /// sphere-to-cylinder distances) never call a pair apart that the
    /// exact GJK query finds closer than its margin: the scene's answer
    /// equals the exact query's for a long rod against a box, a
    /// cylinder and a ball in random poses.
    #[test]
    fn prefilters_agree_with_the_exact_query(
        other in 0usize..3,
        a in proptest::array::uniform6(-1.0f64..1.0),
        b in proptest::array::uniform6(-1.0f64..1.0),
    ) {
        let (scene, rod, body) = rod_and(other);
        let mut pl = scene.placement();
        pl.set(rod, pose(scale(a)));
        pl.set(body, pose(scale(b)));
        let got = scene.first_collision(&mut pl).is_some();
        let p = &scene.pairs[0];
        let (sa, sb) = (&scene.shapes[p.a as usize], &scene.shapes[p.b as usize]);
        let exact = crate::collide::closer_than(
            &scene.world_from_shape(&pl, sa),
            &sa.shape,
            &scene.world_from_shape(&pl, sb),
            &sb.shape,
            p.margin_m,
            &mut Vector3::zeros(),
        );
        proptest::prop_assert_eq!(got, exact);
    }

    /// The directions remembered from one query never change the next
    /// query's answer: a rod against a box or a cylinder placed twice, the
    /// second time near the first (as a planner's steps are) or anywhere,
    /// answers as parry's GJK distance does.
    #[test]
    fn remembered_directions_keep_the_answer(
        other in 0usize..2,
        a in proptest::array::uniform6(-1.0f64..1.0),
        b in proptest::array::uniform6(-1.0f64..1.0),
        step in proptest::array::uniform6(-0.05f64..0.05),
        near in proptest::bool::ANY,
    ) {
        let (scene, rod, body) = rod_and(other);
        let mut pl = scene.placement();
        let first = scale(a);
        pl.set(rod, pose(first));
        pl.set(body, pose(scale(b)));
        scene.first_collision(&mut pl);
        let second = if near {
            std::array::from_fn(|i| first[i] + step[i])
        } else {
            scale(step.map(|v| 20.0 * v))
        };
        pl.set(rod, pose(second));
        let got = scene.first_collision(&mut pl).is_some();
        let p = &scene.pairs[0];
        let (sa, sb) = (&scene.shapes[p.a as usize], &scene.shapes[p.b as usize]);
        let d = crate::collide::distance(
            &scene.world_from_shape(&pl, sa),
            &sa.shape,
            &scene.world_from_shape(&pl, sb),
            &sb.shape,
        );
        proptest::prop_assume!((d - p.margin_m).abs() > 1e-7);
        proptest::prop_assert_eq!(got, d < p.margin_m);
    }
}
