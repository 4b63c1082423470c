//! Solid geometry of cells: the shapes of obstacles, objects and tools, in SI units.

use std::sync::Arc;

use nalgebra::{Point3, Vector3};

use crate::pose::Pose;

/// One primitive solid, centred at its own frame's origin.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Geometry {
    /// A box with half extents along x, y, z (metres).
    Box { half_extents_m: Vector3<f64> },
    /// A cylinder along its frame's z axis, centred at the origin.
    Cylinder { radius_m: f64, length_m: f64 },
    /// A sphere.
    Sphere { radius_m: f64 },
    /// A convex solid: the convex hull of these vertices (metres, shape frame).
    /// Loaded from a Wavefront OBJ file; concave meshes are replaced by their hull.
    ConvexMesh {
        vertices_m: Arc<Vec<Point3<f64>>>,
        source: String,
    },
}

impl Geometry {
    /// Radius of a sphere around the shape frame's origin that holds the solid.
    pub fn bounding_radius_m(&self) -> f64 {
        match self {
            Geometry::Box { half_extents_m } => half_extents_m.norm(),
            Geometry::Cylinder { radius_m, length_m } => radius_m.hypot(length_m / 2.0),
            Geometry::Sphere { radius_m } => *radius_m,
            Geometry::ConvexMesh { vertices_m, .. } => vertices_m
                .iter()
                .map(|v| v.coords.norm())
                .fold(0.0, f64::max),
        }
    }

    /// Short lowercase name of the kind, as written in cell files.
    pub fn kind(&self) -> &'static str {
        match self {
            Geometry::Box { .. } => "box",
            Geometry::Cylinder { .. } => "cylinder",
            Geometry::Sphere { .. } => "sphere",
            Geometry::ConvexMesh { .. } => "mesh",
        }
    }
}

/// A solid placed in its body's frame: `body_from_shape`.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    pub body_from_shape: Pose,
    pub geometry: Geometry,
}

/// Reads the vertices of a Wavefront OBJ text (`v x y z` lines; everything
/// else is ignored, since only the convex hull is used).
pub fn obj_vertices(text: &str, scale: f64) -> Result<Vec<Point3<f64>>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        if it.next() != Some("v") {
            continue;
        }
        let mut c = [0.0; 3];
        for slot in &mut c {
            let tok = it
                .next()
                .ok_or_else(|| format!("line {}: vertex needs three coordinates", i + 1))?;
            *slot = tok
                .parse::<f64>()
                .map_err(|_| format!("line {}: `{tok}` is not a number", i + 1))?;
            if !slot.is_finite() {
                return Err(format!("line {}: coordinate is not finite", i + 1));
            }
        }
        out.push(Point3::new(c[0] * scale, c[1] * scale, c[2] * scale));
    }
    if out.len() < 4 {
        return Err(format!(
            "a mesh needs at least 4 vertices, found {}",
            out.len()
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_reads_vertices_and_rejects_garbage() {
        let v = obj_vertices("# c\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n", 0.001).unwrap();
        assert_eq!(v.len(), 4);
        assert!((v[1].x - 0.001).abs() < 1e-15);
        assert!(obj_vertices("v 0 0\n", 1.0).is_err());
        assert!(obj_vertices("v 0 0 x\n", 1.0).is_err());
        assert!(obj_vertices("v 0 0 0\n", 1.0).is_err());
    }

    #[test]
    fn bounding_radii() {
        let b = Geometry::Box {
            half_extents_m: Vector3::new(3.0, 4.0, 0.0),
        };
        assert!((b.bounding_radius_m() - 5.0).abs() < 1e-12);
        let c = Geometry::Cylinder {
            radius_m: 3.0,
            length_m: 8.0,
        };
        assert!((c.bounding_radius_m() - 5.0).abs() < 1e-12);
    }
}
