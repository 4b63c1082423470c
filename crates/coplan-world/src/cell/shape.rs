//! The collision shapes of a cell's bodies: boxes, cylinders, spheres and
//! convex meshes, in millimetres in the file and metres once loaded.

use std::ops::Range;
use std::sync::Arc;

use toml::Spanned;

use super::load::{Ctx, three};
use super::raw::RawShape;
use super::{CellError, CellErrorKind, Resolve, check_reference};
use crate::geometry::{Geometry, Solid, obj_vertices};

/// The shapes of a body, at least one.
pub(super) fn shapes(
    ctx: &Ctx<'_>,
    raw: &[RawShape],
    field: &str,
    owner_span: Range<usize>,
    resolve: &dyn Resolve,
) -> Result<Vec<Solid>, CellError> {
    if raw.is_empty() {
        return Err(ctx.err(
            owner_span,
            field,
            CellErrorKind::MissingField,
            "needs at least one shape",
        ));
    }
    raw.iter()
        .enumerate()
        .map(|(i, s)| shape(ctx, s, &format!("{field}[{i}]"), resolve))
        .collect()
}

pub(super) fn shape(
    ctx: &Ctx<'_>,
    s: &RawShape,
    field: &str,
    resolve: &dyn Resolve,
) -> Result<Solid, CellError> {
    let f = |x: &str| format!("{field}.{x}");
    let body_from_shape = ctx.pose_or_identity(s.pose.as_ref(), &f("pose"))?;
    let missing = |what: &str| {
        ctx.err(
            s.kind.span(),
            f(what),
            CellErrorKind::MissingGeometryField,
            format!("a `{}` needs `{what}`", s.kind.get_ref()),
        )
    };
    // A length the kind needs, in millimetres and positive.
    let length = |what: &str, v: &Option<Spanned<f64>>| {
        ctx.positive(v.as_ref().ok_or_else(|| missing(what))?, &f(what))
    };
    // The size fields a kind does not take, refused in this order.
    let refuse_all_but = |takes: &[&str]| -> Result<(), CellError> {
        let fields = [
            ("size_mm", s.size_mm.as_ref().map(Spanned::span)),
            ("radius_mm", s.radius_mm.as_ref().map(Spanned::span)),
            ("length_mm", s.length_mm.as_ref().map(Spanned::span)),
            ("file", s.file.as_ref().map(Spanned::span)),
        ];
        for (what, span) in fields {
            if let Some(span) = span.filter(|_| !takes.contains(&what)) {
                return Err(ctx.err(
                    span,
                    f(what),
                    CellErrorKind::UnknownField,
                    format!("a `{}` has no `{what}`", s.kind.get_ref()),
                ));
            }
        }
        Ok(())
    };
    let geometry = match s.kind.get_ref().as_str() {
        "box" => {
            refuse_all_but(&["size_mm"])?;
            let size = s.size_mm.as_ref().ok_or_else(|| missing("size_mm"))?;
            let v = three(ctx, size, &f("size_mm"))?;
            if v.iter().any(|x| *x <= 0.0) {
                return Err(ctx.err(
                    size.span(),
                    f("size_mm"),
                    CellErrorKind::NegativeSize,
                    format!(
                        "every edge must be positive, found [{}, {}, {}]",
                        v.x, v.y, v.z
                    ),
                ));
            }
            Geometry::Box {
                half_extents_m: v / 2000.0,
            }
        }
        "cylinder" => {
            refuse_all_but(&["radius_mm", "length_mm"])?;
            let r = length("radius_mm", &s.radius_mm)?;
            let l = length("length_mm", &s.length_mm)?;
            Geometry::Cylinder {
                radius_m: r / 1000.0,
                length_m: l / 1000.0,
            }
        }
        "sphere" => {
            refuse_all_but(&["radius_mm"])?;
            let r = length("radius_mm", &s.radius_mm)?;
            Geometry::Sphere {
                radius_m: r / 1000.0,
            }
        }
        "mesh" => {
            let file = s.file.as_ref().ok_or_else(|| missing("file"))?;
            let scale = match &s.scale {
                Some(sc) => ctx.positive(sc, &f("scale"))?,
                None => 1.0,
            };
            if let Err(why) = check_reference(file.get_ref()) {
                return Err(ctx.err(file.span(), f("file"), CellErrorKind::BadValue, why));
            }
            let bad_mesh =
                |message: String| ctx.err(file.span(), f("file"), CellErrorKind::BadMesh, message);
            let found = resolve
                .relative(file.get_ref())
                .map_err(&bad_mesh)?
                .ok_or_else(|| {
                    bad_mesh(format!(
                        "mesh file `{}` not found next to the cell",
                        file.get_ref()
                    ))
                })?;
            // OBJ coordinates are millimetres, like every length in a cell.
            let vertices = obj_vertices(&found.text, scale / 1000.0).map_err(|m| {
                ctx.err(
                    file.span(),
                    f("file"),
                    CellErrorKind::BadMesh,
                    format!("{}: {m}", found.label),
                )
            })?;
            Geometry::ConvexMesh {
                vertices_m: Arc::new(vertices),
                source: found.label,
            }
        }
        other => {
            return Err(ctx.err(
                s.kind.span(),
                f("kind"),
                CellErrorKind::UnknownGeometryKind,
                format!("unknown geometry kind `{other}`, expected one of `box`, `cylinder`, `sphere`, `mesh`"),
            ));
        }
    };
    Ok(Solid {
        body_from_shape,
        geometry,
    })
}
