//! A collision scene of named rigid bodies with the guard layer `d_schutz`.
//!
//! Bodies are either *inflated* (robot links, tools, the manipulated object)
//! or not (obstacles), following thesis 6.6.1: a pair collides when its
//! distance is below `d_schutz` times the number of inflated bodies in the
//! pair. Pairs of two fixed bodies, pairs inside one body and allowed pairs
//! are never tested. Each shape carries a bounding sphere, so most pairs
//! are rejected with one squared distance.

use std::sync::Arc;

use nalgebra::{Point3, Vector3};

use crate::collide::{Convex, closer_than, distance, local_box, to_parry};
use crate::geometry::Solid;
use crate::pose::Pose;

mod broad;
use broad::{BoundBox, PlacedBox};

/// Index of a body in a [`CollisionScene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BodyId(pub u32);

/// Whether a body moves with the configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mobility {
    /// Never moves; its pose is fixed when added.
    Fixed { world_from_body: Pose },
    /// Placed for every query through [`Placement::set`].
    Moving,
}

#[derive(Debug, Clone)]
struct Body {
    name: Arc<str>,
    inflated: bool,
    fixed: Option<Pose>,
}

#[derive(Debug, Clone)]
struct ShapeEntry {
    body: u32,
    /// body_from_shape in parry's conventions.
    body_from_parry: Pose,
    shape: Convex,
    center_in_body: Point3<f64>,
    radius_m: f64,
    /// A box around the shape, in the body frame (broad phase).
    bound: BoundBox,
}

#[derive(Debug, Clone, Copy)]
struct ShapePair {
    a: u32,
    b: u32,
    margin_m: f64,
    /// (radius_a + radius_b + margin)²
    reach2: f64,
}

/// The shape pairs of two bodies, behind the bodies' bounding spheres.
#[derive(Debug, Clone, Copy)]
struct BodyPairEntry {
    a: u32,
    b: u32,
    reach2: f64,
    first: u32,
    end: u32,
    /// Whether the boxes of the shapes can separate more than the bodies'
    /// boxes (not when both bodies are one shape each: then they are the same).
    shape_boxes: bool,
}

/// A sphere around all shapes of a body, in the body frame.
#[derive(Debug, Clone, Copy)]
struct BodySphere {
    center: Point3<f64>,
    radius_m: f64,
}

/// Why a body could not be added.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    #[error("body `{body}`: {message}")]
    BadShape { body: String, message: String },
    #[error("no body named `{name}`")]
    UnknownBody { name: String },
    #[error("`{name}` is not a robot of the cell")]
    UnknownRobot { name: String },
    #[error("`{name}` is not an object of the cell")]
    UnknownObject { name: String },
    #[error("the two robots of a two-arm scene must differ, both are `{name}`")]
    SameRobot { name: String },
    #[error("guard layer must be finite and ≥ 0, found {value_m} m")]
    BadGuardLayer { value_m: f64 },
    #[error("robot `{robot}`, link `{link}`: {message}")]
    BadLink {
        robot: String,
        link: String,
        message: String,
    },
}

/// Builds a [`CollisionScene`].
#[derive(Debug, Clone)]
pub struct SceneBuilder {
    d_schutz_m: f64,
    bodies: Vec<Body>,
    shapes: Vec<ShapeEntry>,
    allowed: Vec<(u32, u32)>,
}

impl SceneBuilder {
    /// A scene whose inflated bodies carry a guard layer of `d_schutz_m`.
    pub fn new(d_schutz_m: f64) -> Result<Self, SceneError> {
        if !d_schutz_m.is_finite() || d_schutz_m < 0.0 {
            return Err(SceneError::BadGuardLayer {
                value_m: d_schutz_m,
            });
        }
        Ok(SceneBuilder {
            d_schutz_m,
            bodies: Vec::new(),
            shapes: Vec::new(),
            allowed: Vec::new(),
        })
    }

    /// Adds a body made of `solids` (may be empty: a body without geometry
    /// takes part in nothing).
    pub fn add_body(
        &mut self,
        name: impl Into<Arc<str>>,
        solids: &[Solid],
        inflated: bool,
        mobility: Mobility,
    ) -> Result<BodyId, SceneError> {
        let name = name.into();
        let id = self.bodies.len() as u32;
        for s in solids {
            let (shape, shape_from_parry) =
                to_parry(&s.geometry).map_err(|message| SceneError::BadShape {
                    body: name.to_string(),
                    message,
                })?;
            let body_from_parry = s.body_from_shape * shape_from_parry;
            let (center, half_m) = local_box(&shape);
            let bound = BoundBox {
                owner_from_box: body_from_parry * Pose::translation(center.x, center.y, center.z),
                half_m,
            };
            self.shapes.push(ShapeEntry {
                body: id,
                body_from_parry,
                shape,
                center_in_body: Point3::from(s.body_from_shape.translation.vector),
                radius_m: s.geometry.bounding_radius_m(),
                bound,
            });
        }
        let fixed = match mobility {
            Mobility::Fixed { world_from_body } => Some(world_from_body),
            Mobility::Moving => None,
        };
        self.bodies.push(Body {
            name,
            inflated,
            fixed,
        });
        Ok(BodyId(id))
    }

    /// Never tests `a` against `b`.
    pub fn allow(&mut self, a: BodyId, b: BodyId) {
        let (x, y) = if a.0 <= b.0 { (a.0, b.0) } else { (b.0, a.0) };
        self.allowed.push((x, y));
    }

    /// The body called `name`.
    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| &*b.name == name)
            .map(|i| BodyId(i as u32))
    }

    /// Names of the bodies in id order.
    pub fn body_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| &*b.name)
    }

    /// Finishes the scene: computes the list of shape pairs to test.
    pub fn build(mut self) -> CollisionScene {
        self.allowed.sort_unstable();
        self.allowed.dedup();
        let spheres: Vec<BodySphere> = (0..self.bodies.len())
            .map(|k| {
                let mine: Vec<&ShapeEntry> = self
                    .shapes
                    .iter()
                    .filter(|s| s.body as usize == k)
                    .collect();
                if mine.is_empty() {
                    return BodySphere {
                        center: Point3::origin(),
                        radius_m: 0.0,
                    };
                }
                let n = mine.len() as f64;
                let center = Point3::from(
                    mine.iter()
                        .map(|s| s.center_in_body.coords)
                        .sum::<nalgebra::Vector3<f64>>()
                        / n,
                );
                let radius_m = mine
                    .iter()
                    .map(|s| (s.center_in_body - center).norm() + s.radius_m)
                    .fold(0.0, f64::max);
                BodySphere { center, radius_m }
            })
            .collect();
        let mut pairs = Vec::new();
        let mut body_pairs = Vec::new();
        for bi in 0..self.bodies.len() as u32 {
            for bj in bi + 1..self.bodies.len() as u32 {
                let (a, b) = (&self.bodies[bi as usize], &self.bodies[bj as usize]);
                if (a.fixed.is_some() && b.fixed.is_some())
                    || self.allowed.binary_search(&(bi, bj)).is_ok()
                {
                    continue;
                }
                let margin_m = self.d_schutz_m
                    * (f64::from(u8::from(a.inflated)) + f64::from(u8::from(b.inflated)));
                let first = pairs.len() as u32;
                for (i, si) in self.shapes.iter().enumerate().filter(|(_, s)| s.body == bi) {
                    for (j, sj) in self.shapes.iter().enumerate().filter(|(_, s)| s.body == bj) {
                        let reach = si.radius_m + sj.radius_m + margin_m;
                        pairs.push(ShapePair {
                            a: i as u32,
                            b: j as u32,
                            margin_m,
                            reach2: reach * reach,
                        });
                    }
                }
                let end = pairs.len() as u32;
                if end > first {
                    let reach =
                        spheres[bi as usize].radius_m + spheres[bj as usize].radius_m + margin_m;
                    body_pairs.push(BodyPairEntry {
                        a: bi,
                        b: bj,
                        reach2: reach * reach,
                        first,
                        end,
                        shape_boxes: end - first > 1,
                    });
                }
            }
        }
        // `add_body` pushes a body's shapes in one run.
        let body_shapes = (0..self.bodies.len() as u32)
            .map(|k| {
                let first = self.shapes.iter().position(|s| s.body == k);
                let n = self.shapes.iter().filter(|s| s.body == k).count();
                let first = first.unwrap_or(0) as u32;
                (first, first + n as u32)
            })
            .collect();
        let moving_bodies = (0..self.bodies.len() as u32)
            .filter(|&k| self.bodies[k as usize].fixed.is_none())
            .collect();
        let body_boxes = (0..self.bodies.len() as u32)
            .map(|k| {
                let mine: Vec<BoundBox> = self
                    .shapes
                    .iter()
                    .filter(|s| s.body == k)
                    .map(|s| s.bound)
                    .collect();
                match mine.as_slice() {
                    [] => BoundBox {
                        owner_from_box: Pose::identity(),
                        half_m: Vector3::zeros(),
                    },
                    [only] => *only,
                    _ => BoundBox::around(&mine),
                }
            })
            .collect();
        CollisionScene {
            d_schutz_m: self.d_schutz_m,
            bodies: self.bodies,
            shapes: self.shapes,
            pairs,
            body_pairs,
            spheres,
            body_shapes,
            moving_bodies,
            body_boxes,
            broad_phase: true,
        }
    }
}

/// Named bodies, their convex shapes and the pairs to test. Immutable and
/// `Sync`; per-query data lives in a [`Placement`].
#[derive(Debug, Clone)]
pub struct CollisionScene {
    d_schutz_m: f64,
    bodies: Vec<Body>,
    shapes: Vec<ShapeEntry>,
    pairs: Vec<ShapePair>,
    body_pairs: Vec<BodyPairEntry>,
    spheres: Vec<BodySphere>,
    /// Per body, the range of its shapes in `shapes`.
    body_shapes: Vec<(u32, u32)>,
    /// The bodies that move: only they are updated per query (the fixed ones
    /// are placed once, by [`CollisionScene::placement`]).
    moving_bodies: Vec<u32>,
    /// Per body, a box around all its shapes, in the body frame.
    body_boxes: Vec<BoundBox>,
    /// Whether queries run the broad phase (the boxes) before the exact tests.
    broad_phase: bool,
}

/// Poses of every body for one query, plus scratch space; reuse it across
/// queries (no allocation after [`CollisionScene::placement`]).
#[derive(Debug, Clone)]
pub struct Placement {
    world_from_body: Vec<Pose>,
    /// Per body: whether [`Placement::set`] may move it.
    moving: Vec<bool>,
    centers: Vec<Point3<f64>>,
    body_centers: Vec<Point3<f64>>,
    /// `world_from_shape` of every shape (parry frame). A moving body's
    /// shapes are placed when a query first needs them: when its bounding
    /// sphere reaches another body's.
    shape_poses: Vec<Pose>,
    /// The query a moving body's shape centres and poses were placed for
    /// (compared with `query`).
    placed_for: Vec<u64>,
    /// The number of the present query.
    query: u64,
    /// Per shape pair, a direction (in the first shape's frame) that proved
    /// the pair apart in an earlier query, zero when none: tried before GJK.
    apart_along: Vec<Vector3<f64>>,
    /// The body pair (index into the scene's body pairs) that collided in
    /// the last query, tested first by the next one: successive queries of
    /// a planner lie close together, so a pair that collided once is the
    /// likeliest to collide again. `u32::MAX`: none.
    last_hit: u32,
    /// The broad phase's boxes of every shape and every body in the world,
    /// placed on demand like the shapes (`boxed_for`: the query a moving
    /// body's box was placed for).
    shape_boxes: Vec<PlacedBox>,
    body_boxes: Vec<PlacedBox>,
    boxed_for: Vec<u64>,
}

impl Placement {
    /// Places a moving body (fixed bodies ignore this).
    #[inline]
    pub fn set(&mut self, body: BodyId, world_from_body: Pose) {
        let i = body.0 as usize;
        if self.moving.get(i).copied().unwrap_or(false) {
            self.world_from_body[i] = world_from_body;
        }
    }
    /// The pose last set (or the fixed pose).
    pub fn get(&self, body: BodyId) -> Option<&Pose> {
        self.world_from_body.get(body.0 as usize)
    }
}

/// A colliding (or closest) pair of bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyPair {
    pub a: Arc<str>,
    pub b: Arc<str>,
}

/// Result of a clearance query.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Smallest distance between the real (not inflated) shapes of any tested pair, metres.
    pub distance_m: f64,
    /// That distance minus the pair's guard layers: negative means collision.
    pub margin_m: f64,
    pub a: Arc<str>,
    pub b: Arc<str>,
}

impl CollisionScene {
    /// The same scene queried by the exact tests alone: the same answers,
    /// slower; the reference of the broad phase's tests and benchmark.
    pub fn without_broad_phase(mut self) -> Self {
        self.broad_phase = false;
        self
    }

    /// The guard layer `d_schutz`, metres.
    pub fn d_schutz_m(&self) -> f64 {
        self.d_schutz_m
    }
    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }
    /// Number of shape pairs tested by a full query.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }
    /// The name of a body (`"Puma_1/link3"`, `"Tisch"`).
    pub fn body_name(&self, id: BodyId) -> &Arc<str> {
        &self.bodies[id.0 as usize].name
    }
    /// The body called `name`.
    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| &*b.name == name)
            .map(|i| BodyId(i as u32))
    }

    /// Scratch space with every fixed body in place and moving bodies at the identity.
    pub fn placement(&self) -> Placement {
        let mut p = Placement {
            world_from_body: self
                .bodies
                .iter()
                .map(|b| b.fixed.unwrap_or_else(Pose::identity))
                .collect(),
            moving: self.bodies.iter().map(|b| b.fixed.is_none()).collect(),
            centers: vec![Point3::origin(); self.shapes.len()],
            body_centers: vec![Point3::origin(); self.bodies.len()],
            shape_poses: vec![Pose::identity(); self.shapes.len()],
            placed_for: vec![0; self.bodies.len()],
            query: 0,
            apart_along: vec![Vector3::zeros(); self.pairs.len()],
            last_hit: u32::MAX,
            shape_boxes: vec![PlacedBox::default(); self.shapes.len()],
            body_boxes: vec![PlacedBox::default(); self.bodies.len()],
            boxed_for: vec![0; self.bodies.len()],
        };
        // The fixed shapes once and for all (and the moving ones at the
        // identity).
        for (k, s) in self.shapes.iter().enumerate() {
            let body = &p.world_from_body[s.body as usize];
            p.centers[k] = body * s.center_in_body;
            p.shape_poses[k] = body * s.body_from_parry;
            p.shape_boxes[k] = s.bound.placed(body);
        }
        for (k, s) in self.spheres.iter().enumerate() {
            p.body_centers[k] = p.world_from_body[k] * s.center;
            p.body_boxes[k] = self.body_boxes[k].placed(&p.world_from_body[k]);
        }
        p
    }

    /// Starts a query: the bounding-sphere centres of the moving bodies;
    /// their shapes are placed on demand ([`CollisionScene::place_shapes`]).
    fn update_centers(&self, placement: &mut Placement) {
        placement.query += 1;
        for &k in &self.moving_bodies {
            let k = k as usize;
            placement.body_centers[k] = placement.world_from_body[k] * self.spheres[k].center;
        }
    }

    /// Starts a query and places every shape (for queries that visit all pairs).
    fn update_all(&self, placement: &mut Placement) {
        self.update_centers(placement);
        for &k in &self.moving_bodies {
            self.place_shapes(placement, k);
        }
    }

    /// Places the shapes of body `k` for the present query, unless it is fixed
    /// or they are placed already.
    #[inline]
    fn place_shapes(&self, placement: &mut Placement, k: u32) {
        let k = k as usize;
        if !placement.moving[k] || placement.placed_for[k] == placement.query {
            return;
        }
        placement.placed_for[k] = placement.query;
        let body = placement.world_from_body[k];
        let (first, end) = self.body_shapes[k];
        for i in first as usize..end as usize {
            let s = &self.shapes[i];
            placement.centers[i] = body * s.center_in_body;
            placement.shape_poses[i] = body * s.body_from_parry;
            if self.broad_phase {
                placement.shape_boxes[i] = s.bound.placed(&body);
            }
        }
    }

    /// Places the box around body `k` for the present query, unless it is
    /// fixed or placed already.
    #[inline]
    fn place_body_box(&self, placement: &mut Placement, k: u32) {
        let k = k as usize;
        if !placement.moving[k] || placement.boxed_for[k] == placement.query {
            return;
        }
        placement.boxed_for[k] = placement.query;
        placement.body_boxes[k] = self.body_boxes[k].placed(&placement.world_from_body[k]);
    }

    /// The broad phase of body pair `bp`: whether the bodies' boxes prove it apart.
    #[inline]
    fn bodies_apart(&self, placement: &mut Placement, bp: &BodyPairEntry) -> bool {
        self.place_body_box(placement, bp.a);
        self.place_body_box(placement, bp.b);
        let margin_m = self.pairs[bp.first as usize].margin_m;
        placement.body_boxes[bp.a as usize].apart(&placement.body_boxes[bp.b as usize], margin_m)
    }

    /// Whether shape pair `p` is certainly apart, from bounding spheres,
    /// the shapes' boxes when `boxes` and, for boxes and cylinders, the
    /// other shape's sphere against the shape itself.
    #[inline]
    fn pair_apart(&self, placement: &Placement, p: &ShapePair, boxes: bool) -> bool {
        let (ca, cb) = (
            &placement.centers[p.a as usize],
            &placement.centers[p.b as usize],
        );
        if (ca - cb).norm_squared() > p.reach2 {
            return true;
        }
        if boxes
            && placement.shape_boxes[p.a as usize]
                .apart(&placement.shape_boxes[p.b as usize], p.margin_m)
        {
            return true;
        }
        let (sa, sb) = (&self.shapes[p.a as usize], &self.shapes[p.b as usize]);
        let (wa, wb) = (
            &placement.shape_poses[p.a as usize],
            &placement.shape_poses[p.b as usize],
        );
        for (bx, w_bx, other, c_other) in [(sa, wa, sb, cb), (sb, wb, sa, ca)] {
            // The exact distance from the other shape's bounding-sphere centre
            // to a box or a cylinder (parry's cylinders stand on their local
            // y axis): beyond the sphere's radius plus the margin the pair is
            // apart. For long shapes (the rod, the pedestals) this is far
            // tighter than the bounding spheres.
            let outside2 = match &bx.shape {
                Convex::Cuboid(cub) => {
                    let local = w_bx.inverse_transform_point(c_other);
                    (local.coords.abs() - cub.half_extents)
                        .sup(&nalgebra::Vector3::zeros())
                        .norm_squared()
                }
                Convex::Cylinder(cyl) => {
                    let local = w_bx.inverse_transform_point(c_other);
                    let radial = (local.x.hypot(local.z) - cyl.radius).max(0.0);
                    let axial = (local.y.abs() - cyl.half_height).max(0.0);
                    radial * radial + axial * axial
                }
                _ => continue,
            };
            let reach = other.radius_m + p.margin_m;
            if outside2 > reach * reach {
                return true;
            }
        }
        false
    }

    #[inline]
    fn world_from_shape(&self, placement: &Placement, s: &ShapeEntry) -> Pose {
        placement.world_from_body[s.body as usize] * s.body_from_parry
    }

    /// The first colliding pair of bodies (inflation included), if any.
    pub fn first_collision(&self, placement: &mut Placement) -> Option<(BodyId, BodyId)> {
        self.update_centers(placement);
        self.first_collision_prepared(placement)
    }

    fn first_collision_prepared(&self, placement: &mut Placement) -> Option<(BodyId, BodyId)> {
        let hint = placement.last_hit as usize;
        if let Some(bp) = self.body_pairs.get(hint) {
            if self.body_pair_collides(placement, bp) {
                return Some((BodyId(bp.a), BodyId(bp.b)));
            }
        }
        for (k, bp) in self.body_pairs.iter().enumerate() {
            if k != hint && self.body_pair_collides(placement, bp) {
                placement.last_hit = k as u32;
                return Some((BodyId(bp.a), BodyId(bp.b)));
            }
        }
        None
    }

    /// Whether some shape pair of the body pair `bp` is closer than its margin.
    #[inline(always)]
    fn body_pair_collides(&self, placement: &mut Placement, bp: &BodyPairEntry) -> bool {
        let (ca, cb) = (
            &placement.body_centers[bp.a as usize],
            &placement.body_centers[bp.b as usize],
        );
        if (ca - cb).norm_squared() > bp.reach2 {
            return false;
        }
        if self.broad_phase && self.bodies_apart(placement, bp) {
            return false;
        }
        self.place_shapes(placement, bp.a);
        self.place_shapes(placement, bp.b);
        let boxes = self.broad_phase && bp.shape_boxes;
        for k in bp.first as usize..bp.end as usize {
            let p = &self.pairs[k];
            if self.pair_apart(placement, p, boxes) {
                continue;
            }
            let (sa, sb) = (&self.shapes[p.a as usize], &self.shapes[p.b as usize]);
            let (wa, wb) = (
                &placement.shape_poses[p.a as usize],
                &placement.shape_poses[p.b as usize],
            );
            if closer_than(
                wa,
                &sa.shape,
                wb,
                &sb.shape,
                p.margin_m,
                &mut placement.apart_along[k],
            ) {
                return true;
            }
        }
        false
    }

    /// Like [`first_collision`](Self::first_collision), with names.
    pub fn first_collision_named(&self, placement: &mut Placement) -> Option<BodyPair> {
        self.first_collision(placement).map(|(a, b)| BodyPair {
            a: self.body_name(a).clone(),
            b: self.body_name(b).clone(),
        })
    }

    /// Every colliding pair of bodies (each pair once, in scene order).
    pub fn all_collisions(&self, placement: &mut Placement, out: &mut Vec<(BodyId, BodyId)>) {
        out.clear();
        self.update_centers(placement);
        for bp in &self.body_pairs {
            if self.body_pair_collides(placement, bp) {
                out.push((BodyId(bp.a), BodyId(bp.b)));
            }
        }
    }

    /// The pair with the smallest margin (distance minus guard layers);
    /// `None` when the scene tests no pairs.
    pub fn clearance(&self, placement: &mut Placement) -> Option<Clearance> {
        self.update_all(placement);
        let mut best: Option<(f64, f64, usize)> = None;
        for (k, p) in self.pairs.iter().enumerate() {
            let (sa, sb) = (&self.shapes[p.a as usize], &self.shapes[p.b as usize]);
            let (ca, cb) = (
                &placement.centers[p.a as usize],
                &placement.centers[p.b as usize],
            );
            let lower_bound = (ca - cb).norm() - sa.radius_m - sb.radius_m - p.margin_m;
            if let Some((m, _, _)) = best {
                if lower_bound >= m {
                    continue;
                }
            }
            let (wa, wb) = (
                self.world_from_shape(placement, sa),
                self.world_from_shape(placement, sb),
            );
            let d = distance(&wa, &sa.shape, &wb, &sb.shape);
            let m = d - p.margin_m;
            if best.is_none_or(|(bm, _, _)| m < bm) {
                best = Some((m, d, k));
            }
        }
        best.map(|(margin_m, distance_m, k)| {
            let p = self.pairs[k];
            Clearance {
                distance_m,
                margin_m,
                a: self
                    .body_name(BodyId(self.shapes[p.a as usize].body))
                    .clone(),
                b: self
                    .body_name(BodyId(self.shapes[p.b as usize].body))
                    .clone(),
            }
        })
    }

    /// Placement-prepared query for callers that already updated every body.
    pub(crate) fn first_collision_after_update(
        &self,
        placement: &mut Placement,
    ) -> Option<(BodyId, BodyId)> {
        self.first_collision(placement)
    }
}

#[cfg(test)]
mod tests;
