//! Draws each shipped cell seen from above (x-y) and from the front (x-z) as
//! SVG, with the robots at a START pose of a thesis task: `docs/cells/*.svg`.
//!
//! `cargo run --release -p coplan-world --example cell_svg -- docs/cells`

use std::fmt::Write as _;

use coplan_world::{
    Cell, CellSearchPath, Geometry, Pose, Solid, TwoArmScene, Validity, pose_from_language as p,
};
use nalgebra::Point3;

/// Points on the surface of a solid (world coordinates, metres).
fn outline(world_from_body: &Pose, s: &Solid) -> Vec<Point3<f64>> {
    let w = world_from_body * s.body_from_shape;
    let mut local = Vec::new();
    match &s.geometry {
        Geometry::Box { half_extents_m: h } => {
            for i in 0..8 {
                let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
                let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
                let sz = if i & 4 == 0 { -1.0 } else { 1.0 };
                local.push(Point3::new(sx * h.x, sy * h.y, sz * h.z));
            }
        }
        Geometry::Cylinder { radius_m, length_m } => {
            for k in 0..24 {
                let a = std::f64::consts::TAU * f64::from(k) / 24.0;
                for z in [-length_m / 2.0, length_m / 2.0] {
                    local.push(Point3::new(radius_m * a.cos(), radius_m * a.sin(), z));
                }
            }
        }
        Geometry::Sphere { radius_m } => {
            for k in 0..24 {
                let a = std::f64::consts::TAU * f64::from(k) / 24.0;
                let r = *radius_m;
                local.extend([
                    Point3::new(r * a.cos(), r * a.sin(), 0.0),
                    Point3::new(r * a.cos(), 0.0, r * a.sin()),
                    Point3::new(0.0, r * a.cos(), r * a.sin()),
                ]);
            }
        }
        Geometry::ConvexMesh { vertices_m, .. } => local.extend(vertices_m.iter().copied()),
        _ => {}
    }
    local.iter().map(|q| w * q).collect()
}

/// Convex hull of 2-D points (monotone chain).
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

struct Drawing {
    /// (points in world, fill colour, label)
    items: Vec<(Vec<Point3<f64>>, &'static str)>,
}

fn view(
    d: &Drawing,
    title: &str,
    axes: (usize, usize),
    range: ((f64, f64), (f64, f64)),
    ox: f64,
    out: &mut String,
) {
    let ((x0, x1), (y0, y1)) = range;
    let scale = 300.0 / (x1 - x0);
    let h = (y1 - y0) * scale;
    let _ = writeln!(
        out,
        r##"<g transform="translate({ox},50)"><text x="0" y="-10" font-size="13">{title}</text><rect x="0" y="0" width="300" height="{h:.1}" fill="none" stroke="#999"/>"##
    );
    for (pts, colour) in &d.items {
        let pts2: Vec<(f64, f64)> = pts
            .iter()
            .map(|q| ((q[axes.0] - x0) * scale, (y1 - q[axes.1]) * scale))
            .collect();
        let poly: Vec<String> = hull(pts2)
            .iter()
            .map(|(x, y)| format!("{x:.1},{y:.1}"))
            .collect();
        let _ = writeln!(
            out,
            r#"<polygon points="{}" fill="{colour}" fill-opacity="0.45" stroke="{colour}" stroke-width="0.6"/>"#,
            poly.join(" ")
        );
    }
    // 1 m scale bar
    let _ = writeln!(
        out,
        r#"<line x1="5" y1="{y:.1}" x2="{x:.1}" y2="{y:.1}" stroke="black"/><text x="8" y="{t:.1}" font-size="10">1 m</text></g>"#,
        y = h - 6.0,
        x = 5.0 + scale,
        t = h - 9.0
    );
}

fn draw(
    cell: &Cell,
    object: &str,
    grasps: [[f64; 6]; 2],
    poses: &[[f64; 6]],
    title: &str,
) -> String {
    let mut d = Drawing { items: Vec::new() };
    for o in &cell.obstacles {
        for s in &o.solids {
            d.items
                .push((outline(&o.world_from_obstacle, s), "#777777"));
        }
    }
    let scene = TwoArmScene::new(
        cell,
        object,
        ["Puma_1", "Puma_2"],
        [p(&grasps[0]), p(&grasps[1])],
        cell.guard_layer_m,
    )
    .expect("scene");
    let mut scratch = scene.scratch();
    for (n, pose) in poses.iter().enumerate() {
        let world_from_object = p(pose);
        let obj = cell.object(object).expect("object");
        for s in &obj.solids {
            d.items.push((
                outline(&world_from_object, s),
                if n == 0 { "#2a9d2a" } else { "#9fd89f" },
            ));
        }
        if n > 0 {
            continue;
        }
        let q = scene.composite_states().iter().find_map(|k| {
            match scene.check(&mut scratch, *k, &world_from_object) {
                Validity::Valid { q } => Some(q),
                _ => None,
            }
        });
        let Some(q) = q else { continue };
        for (i, name) in ["Puma_1", "Puma_2"].iter().enumerate() {
            let r = cell.robot(name).expect("robot");
            let colour = if i == 0 { "#1f5fbf" } else { "#bf3f1f" };
            let mut poses = Vec::new();
            r.robot.link_poses(&q[i], &mut poses);
            for (link, base_from_link) in r.robot.links().iter().zip(&poses) {
                for c in &link.collision {
                    let g = match &c.geometry {
                        coplan_robot::Geometry::Box { half_extents_m } => Geometry::Box {
                            half_extents_m: *half_extents_m,
                        },
                        coplan_robot::Geometry::Cylinder { radius_m, length_m } => {
                            Geometry::Cylinder {
                                radius_m: *radius_m,
                                length_m: *length_m,
                            }
                        }
                        coplan_robot::Geometry::Sphere { radius_m } => Geometry::Sphere {
                            radius_m: *radius_m,
                        },
                        _ => continue,
                    };
                    let solid = Solid {
                        body_from_shape: c.link_from_shape,
                        geometry: g,
                    };
                    d.items.push((
                        outline(&(r.world_from_base * base_from_link), &solid),
                        colour,
                    ));
                }
            }
            let world_from_flange = r.world_from_base * r.robot.forward(&q[i]);
            for s in &r.tool {
                d.items.push((outline(&world_from_flange, s), colour));
            }
        }
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="660" height="440" font-family="sans-serif"><text x="10" y="16" font-size="14">{title}</text>"#
    );
    view(
        &d,
        "top view (x right, y up)",
        (0, 1),
        ((-1.2, 1.2), (-1.4, 1.3)),
        10.0,
        &mut out,
    );
    view(
        &d,
        "front view (x right, z up)",
        (0, 2),
        ((-1.2, 1.2), (0.0, 2.2)),
        340.0,
        &mut out,
    );
    out.push_str("</svg>\n");
    out
}

/// (cell, object, grasps of Puma_1 and Puma_2, object poses (START first), title)
type Job = (
    &'static str,
    &'static str,
    [[f64; 6]; 2],
    Vec<[f64; 6]>,
    &'static str,
);

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/cells".to_owned());
    std::fs::create_dir_all(&dir).expect("output directory");
    let block = [
        [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
        [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
    ];
    let kiste = [
        [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
    ];
    let stange = [
        [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
    ];
    let jobs: [Job; 3] = [
        (
            "Zwei_Pumas",
            "Stange",
            stange,
            vec![[67.0, -356.0, 1062.0, 86.0, -157.0, 1.0]],
            "Zwei_Pumas with STANGE at START (Puma_1 blue, Puma_2 red)",
        ),
        (
            "Zwei_Pumas_mit_Tisch",
            "Block",
            block,
            vec![
                [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
                [94.0, 900.0, 1027.0, 0.0, 0.0, 0.0],
            ],
            "Zwei_Pumas_mit_Tisch with TRANSPORT at START (GOAL light green)",
        ),
        (
            "Zwei_Pumas_mit_Tisch_und_Kiste",
            "Block",
            kiste,
            vec![
                [0.0, 880.0, 900.0, 0.0, 0.0, 0.0],
                [94.0, -230.0, 995.0, 0.0, 0.0, 0.0],
            ],
            "Zwei_Pumas_mit_Tisch_und_Kiste with KISTE at START (GOAL light green)",
        ),
    ];
    for (name, object, grasps, poses, title) in jobs {
        let cell = CellSearchPath::new().load(name).expect("shipped cell");
        let svg = draw(&cell, object, grasps, &poses, title);
        let path = format!("{dir}/{name}.svg");
        std::fs::write(&path, svg).expect("write svg");
        println!("wrote {path}");
    }
}
