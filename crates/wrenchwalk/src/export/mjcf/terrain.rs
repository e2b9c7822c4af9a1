//! The terrain as MJCF: assets (meshes, a height field) and world geoms, from
//! [`Terrain::solids`](wrenchwalk_terrain::Terrain::solids).
//!
//! MuJoCo collides a mesh geom as the convex hull of its vertices, so a convex piece given by
//! its vertices is exact. The ground is a plane; a height field becomes MuJoCo's `hfield`; a
//! user's triangle surface, which has no convex decomposition, becomes one thin prism per
//! triangle (its top face is the triangle itself).

use nalgebra::Vector3;
use wrenchwalk_terrain::{HeightGrid, RIM_SIDES, Solid, TriangleSoup};

use wrenchwalk_io::xml::{Element, num, nums};

/// How deep below each triangle of a user's surface its prism reaches (along the triangle's
/// inward normal), metres: deep enough that a foot cannot pass through it in one time step.
pub(super) const SURFACE_PRISM_DEPTH: f64 = 0.05;

/// The class the terrain geoms use (contact flags, friction, colour), defined by the scene.
pub(crate) const TERRAIN_CLASS: &str = "terrain";

/// A triangle whose area is below this (m²) has no normal and is left out of a surface.
const DEGENERATE_AREA: f64 = 1e-12;

/// The terrain's part of a scene.
#[derive(Debug, Clone, Default)]
pub(crate) struct TerrainMjcf {
    /// `<mesh>` and `<hfield>` elements for `<asset>`.
    pub assets: Vec<Element>,
    /// `<geom>` elements for `<worldbody>`.
    pub geoms: Vec<Element>,
    /// What the reader of the scene should know (approximations), one sentence each.
    pub notes: Vec<String>,
}

/// A scene-file name from a solid's name: lower case, `_` for anything but letters and digits.
pub(super) fn mjcf_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

fn geom(name: &str, kind: &str) -> Element {
    Element::new("geom")
        .attr("name", name)
        .attr("class", TERRAIN_CLASS)
        .attr("type", kind)
}

fn vertex_list(vertices: &[Vector3<f64>]) -> String {
    nums(vertices.iter().flat_map(|v| [v.x, v.y, v.z]))
}

fn convex(out: &mut TerrainMjcf, name: &str, vertices: &[Vector3<f64>]) {
    out.assets.push(
        Element::new("mesh")
            .attr("name", name)
            .attr("vertex", vertex_list(vertices)),
    );
    out.geoms.push(geom(name, "mesh").attr("mesh", name));
}

/// MuJoCo's `hfield`: centred on its geom, `size = (half x, half y, elevation, base depth)`,
/// columns along x, rows along y written like an image's, the first at the highest y (MuJoCo
/// 4.1 stores the attribute's first row as its last, at the lowest y), elevations in `[0, 1]`
/// scaled by `size[2]` above the geom, the solid reaching `size[3]` below it.
fn height_field(out: &mut TerrainMjcf, grid: &HeightGrid, base: f64) {
    let ((nx, ny), origin, spacing, heights) =
        (grid.size(), grid.origin(), grid.spacing(), grid.heights());
    let lo = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let half = (
        0.5 * spacing.x * (nx - 1) as f64,
        0.5 * spacing.y * (ny - 1) as f64,
    );
    // MuJoCo needs a positive elevation scale even for a level field (all samples 0 then).
    let elevation = if hi > lo { hi - lo } else { 1.0 };
    let samples = nums(
        (0..ny)
            .rev()
            .flat_map(|iy| &heights[iy * nx..(iy + 1) * nx])
            .map(|h| (h - lo) / elevation),
    );
    out.assets.push(
        Element::new("hfield")
            .attr("name", "heightfield")
            .attr("nrow", ny.to_string())
            .attr("ncol", nx.to_string())
            .attr("size", nums([half.0, half.1, elevation, lo - base]))
            .attr("elevation", samples),
    );
    out.geoms.push(
        geom("heightfield", "hfield")
            .attr("hfield", "heightfield")
            .attr("pos", nums([origin.x + half.0, origin.y + half.1, lo])),
    );
    out.notes.push(format!(
        "The height field ({nx} x {ny} nodes) is MuJoCo's hfield, which stores its samples in \
         single precision (to about {} m here).",
        num(f32::EPSILON as f64 * elevation)
    ));
}

fn surface(out: &mut TerrainMjcf, soup: &TriangleSoup) {
    let mut skipped = 0;
    let mut written = 0;
    for (k, t) in soup.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| soup.vertices[i as usize]);
        let n = (b - a).cross(&(c - a));
        if 0.5 * n.norm() < DEGENERATE_AREA {
            skipped += 1;
            continue;
        }
        // Counter-clockwise seen from outside: the solid lies along -n.
        let down = -n.normalize() * SURFACE_PRISM_DEPTH;
        let name = format!("surface_triangle_{k}");
        convex(out, &name, &[a, b, c, a + down, b + down, c + down]);
        written += 1;
    }
    out.notes.push(format!(
        "The terrain mesh is written as {written} prisms, one per triangle, each \
         {SURFACE_PRISM_DEPTH} m deep below its triangle (MuJoCo would collide the whole mesh as \
         its convex hull){}.",
        if skipped > 0 {
            format!("; {skipped} triangles of zero area are left out")
        } else {
            String::new()
        }
    ));
}

/// The MJCF of `solids` (world frame): every solid where the terrain has it.
pub(crate) fn terrain_mjcf(solids: &[Solid]) -> TerrainMjcf {
    let mut out = TerrainMjcf::default();
    let mut grounds = 0;
    for solid in solids {
        match solid {
            Solid::Ground { height } => {
                let name = match grounds {
                    0 => "ground".to_string(),
                    n => format!("ground_{n}"),
                };
                grounds += 1;
                out.geoms.push(
                    geom(&name, "plane")
                        .attr("pos", nums([0.0, 0.0, *height]))
                        .attr("size", "0 0 0.25")
                        .attr("material", "grid"),
                );
            }
            Solid::Convex { name, vertices } => convex(&mut out, &mjcf_name(name), vertices),
            Solid::HeightField { grid, base } => height_field(&mut out, grid, *base),
            Solid::Surface { soup } => surface(&mut out, soup),
        }
    }
    if !out.assets.iter().all(|a| a.name() == "hfield") {
        out.notes.push(
            "MuJoCo stores mesh vertices in single precision: the terrain's pieces are where \
             the scenario puts them to about 1e-8 m."
                .into(),
        );
    }
    if solids
        .iter()
        .any(|s| matches!(s, Solid::Convex { name, .. } if name.starts_with("cylinder")))
    {
        out.notes.push(format!(
            "Each cylinder is a prism over a {RIM_SIDES}-sided polygon, as in wrenchwalk's own \
             terrain model."
        ));
    }
    out
}
