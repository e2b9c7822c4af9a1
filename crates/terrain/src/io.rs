//! Terrain files: TOML naming one terrain, with degrees in `*_deg` fields and metres elsewhere.
//! Errors name the file, the field and the line. The format is documented in
//! `docs/scenarios.md`.

use std::ops::Range;
use std::path::Path;

use nalgebra::{Vector2, Vector3};
use serde::Deserialize;
use toml::Spanned;

use crate::bounds::{
    MAX_CYLINDERS, MAX_HEIGHTFIELD_NODES, MAX_MESH_TRIANGLES, MAX_SLOPE_PIECES,
    MIN_HEIGHTFIELD_SPACING,
};
use crate::cylinders::{Arc, ArcCylinder, CylinderField, Facing, Side, SlopedCylinder};
use crate::error::TerrainError;
use crate::flat::Flat;
use crate::heightfield::HeightGrid;
use crate::mesh::{MeshTerrain, TriangleSoup};
use crate::meshfile::{read_obj, read_stl};
use crate::slopes::{SlopePiece, SlopeRun};
use crate::source::{FileError, FileSource, FileSystem, ReadError, TomlText, read_text, resolve};
use crate::terrain::Terrain;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[allow(dead_code)]
    name: Option<String>,
    #[allow(dead_code)]
    notes: Option<String>,
    flat: Option<Spanned<RawFlat>>,
    slopes: Option<Spanned<RawSlopes>>,
    cylinders: Option<Spanned<RawCylinders>>,
    heightfield: Option<Spanned<RawHeightField>>,
    mesh: Option<Spanned<RawMesh>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFlat {
    height: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSlopes {
    start: Option<[f64; 3]>,
    heading_deg: Option<f64>,
    width: f64,
    piece: Vec<Spanned<RawPiece>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPiece {
    inclination_deg: f64,
    length: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCylinders {
    ground: Option<f64>,
    radius: Option<f64>,
    arc: Option<RawArc>,
    cylinder: Vec<Spanned<RawCylinder>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArc {
    start: [f64; 2],
    heading_deg: f64,
    radius: f64,
    sweep_deg: f64,
    lateral_offset: f64,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawSide {
    Left,
    Right,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawFacing {
    Inward,
    Outward,
    Forward,
    Backward,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCylinder {
    side: Option<RawSide>,
    arc_deg: Option<f64>,
    faces: Option<RawFacing>,
    center: Option<[f64; 2]>,
    facing_deg: Option<f64>,
    central_height: f64,
    inclination_deg: f64,
    radius: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeightField {
    origin: [f64; 2],
    spacing: [f64; 2],
    heights: Vec<Vec<f64>>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum RawUp {
    Z,
    Y,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    file: String,
    scale: Option<f64>,
    up: Option<RawUp>,
}

/// A terrain file's text, for errors that name a line and field of it.
struct Ctx<'a> {
    toml: TomlText<'a>,
}

impl Ctx<'_> {
    fn err(
        &self,
        span: &Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> TerrainError {
        self.toml.error(span, field, message).into()
    }

    /// An error at the first table past `max` of `list` when it has more: `what` (a slope
    /// run, say) has at most `max` of `field`.
    fn at_most<T>(
        &self,
        list: &[Spanned<T>],
        max: usize,
        field: &str,
        what: &str,
    ) -> Result<(), TerrainError> {
        match list.get(max) {
            Some(extra) => Err(self.err(
                &extra.span(),
                field,
                format!(
                    "{what} has at most {max} [[{field}]], this one {}",
                    list.len()
                ),
            )),
            None => Ok(()),
        }
    }

    /// Re-labels a builder's error with the file, a field and the line of `span`.
    fn wrap(&self, span: &Range<usize>, field: &str, e: TerrainError) -> TerrainError {
        match e {
            TerrainError::InvalidParameter { what, reason } => {
                self.err(span, field, format!("{what}: {reason}"))
            }
            other => other,
        }
    }
}

impl Terrain {
    /// Reads a terrain file from disk. Relative paths inside it (a mesh file) resolve against
    /// the file's directory.
    ///
    /// ```no_run
    /// use wrenchwalk_terrain::{Surface, Terrain};
    /// let t = Terrain::from_file("fixtures/terrains/slope-set-1.toml")?;
    /// println!("{} terrain, height at 1 m: {:?}", t.kind(), t.height_at(1.0, 0.0));
    /// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
    /// ```
    pub fn from_file(path: impl AsRef<Path>) -> Result<Terrain, TerrainError> {
        Self::from_source(&FileSystem, path)
    }

    /// Reads a terrain file, and the mesh file it may name, from `source`. Relative paths
    /// resolve against the terrain file's directory, as on disk.
    pub fn from_source(
        source: &dyn FileSource,
        path: impl AsRef<Path>,
    ) -> Result<Terrain, TerrainError> {
        let path = path.as_ref();
        let text = read_text(source, path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_source(source, &text, &path.display().to_string(), &base)
    }

    /// Parses terrain-file text; `file` names it in errors and `base_dir` anchors relative
    /// paths (a mesh file, read from disk).
    ///
    /// ```
    /// use wrenchwalk_terrain::{FileError, Surface, Terrain, TerrainError};
    /// let t = Terrain::from_toml_str("[flat]\nheight = 0.2\n", "ground.toml", ".".as_ref())?;
    /// assert!((t.height_at(0.0, 0.0).unwrap() - 0.2).abs() < 1e-12);
    /// let e = Terrain::from_toml_str("[flat]\nheigth = 0.2\n", "ground.toml", ".".as_ref()).unwrap_err();
    /// assert!(matches!(e, TerrainError::File(FileError { line: 2, ref field, .. }) if field == "heigth"));
    /// # Ok::<(), TerrainError>(())
    /// ```
    pub fn from_toml_str(src: &str, file: &str, base_dir: &Path) -> Result<Terrain, TerrainError> {
        Self::from_toml_source(&FileSystem, src, file, base_dir)
    }

    /// As [`Terrain::from_toml_str`], with the files the text names read from `source`.
    pub fn from_toml_source(
        source: &dyn FileSource,
        src: &str,
        file: &str,
        base_dir: &Path,
    ) -> Result<Terrain, TerrainError> {
        let toml = TomlText::new(file, src);
        let raw: RawFile = toml::from_str(src).map_err(|e| toml.toml_error(&e))?;
        let cx = Ctx { toml };
        let given = [
            raw.flat.as_ref().map(|s| s.span()),
            raw.slopes.as_ref().map(|s| s.span()),
            raw.cylinders.as_ref().map(|s| s.span()),
            raw.heightfield.as_ref().map(|s| s.span()),
            raw.mesh.as_ref().map(|s| s.span()),
        ];
        let spans: Vec<Range<usize>> = given.into_iter().flatten().collect();
        if spans.len() != 1 {
            let at = spans.get(1).cloned().unwrap_or(0..0);
            return Err(cx.err(
                &at,
                "terrain",
                format!(
                    "a terrain file needs exactly one of [flat], [slopes], [cylinders], [heightfield], [mesh]; found {}",
                    spans.len()
                ),
            ));
        }
        if let Some(f) = raw.flat {
            let span = f.span();
            let f = f.into_inner();
            return Flat::new(f.height.unwrap_or(0.0))
                .map(Terrain::Flat)
                .map_err(|e| cx.wrap(&span, "flat.height", e));
        }
        if let Some(s) = raw.slopes {
            return slopes(&cx, s).map(Terrain::Slopes);
        }
        if let Some(c) = raw.cylinders {
            return cylinders(&cx, c).map(Terrain::Cylinders);
        }
        if let Some(h) = raw.heightfield {
            let span = h.span();
            let h = h.into_inner();
            let nx = h.heights.first().map_or(0, Vec::len);
            if let Some(bad) = h.heights.iter().position(|r| r.len() != nx) {
                return Err(cx.err(
                    &span,
                    format!("heightfield.heights[{bad}]"),
                    format!(
                        "every row needs {nx} values like the first, row {bad} has {}",
                        h.heights[bad].len()
                    ),
                ));
            }
            let ny = h.heights.len();
            if nx.saturating_mul(ny) > MAX_HEIGHTFIELD_NODES {
                return Err(cx.err(
                    &span,
                    "heightfield.heights",
                    format!(
                        "{nx} × {ny} nodes, more than the {MAX_HEIGHTFIELD_NODES} a height field may have: use a coarser grid"
                    ),
                ));
            }
            for (axis, s) in ["x", "y"].iter().zip(h.spacing) {
                if !(s >= MIN_HEIGHTFIELD_SPACING && s.is_finite()) {
                    return Err(cx.err(
                        &span,
                        format!("heightfield.spacing.{axis}"),
                        format!(
                            "must be finite and at least {MIN_HEIGHTFIELD_SPACING} m (footholds are checked on a 1 cm grid), got {s}"
                        ),
                    ));
                }
            }
            return HeightGrid::new(
                Vector2::from(h.origin),
                Vector2::from(h.spacing),
                nx,
                ny,
                h.heights.into_iter().flatten().collect(),
            )
            .map(Terrain::HeightField)
            .map_err(|e| cx.wrap(&span, "heightfield", e));
        }
        if let Some(m) = raw.mesh {
            let span = m.span();
            let m = m.into_inner();
            let path = resolve(base_dir, &m.file);
            let mut soup = load_mesh_from(source, &path)?;
            if soup.triangles.len() > MAX_MESH_TRIANGLES {
                return Err(cx.err(
                    &span,
                    "mesh.file",
                    format!(
                        "{} has {} triangles, more than the {MAX_MESH_TRIANGLES} a terrain mesh may have: decimate it",
                        path.display(),
                        soup.triangles.len()
                    ),
                ));
            }
            let scale = m.scale.unwrap_or(1.0);
            if !(scale.is_finite() && scale > 0.0) {
                return Err(cx.err(
                    &span,
                    "mesh.scale",
                    format!("must be positive and finite, got {scale}"),
                ));
            }
            let y_up = m.up == Some(RawUp::Y);
            for v in &mut soup.vertices {
                let p = if y_up {
                    Vector3::new(v.x, -v.z, v.y)
                } else {
                    *v
                };
                *v = p * scale;
            }
            return MeshTerrain::new(soup)
                .map(Terrain::Mesh)
                .map_err(|e| cx.wrap(&span, "mesh.file", e));
        }
        Err(cx.err(&(0..0), "terrain", "no terrain given"))
    }
}

/// Reads a mesh file from disk, OBJ or STL by its extension (case-insensitive).
pub fn load_mesh(path: &Path) -> Result<TriangleSoup, TerrainError> {
    load_mesh_from(&FileSystem, path)
}

/// Reads a mesh file from `source`, OBJ or STL by its extension (case-insensitive).
pub fn load_mesh_from(source: &dyn FileSource, path: &Path) -> Result<TriangleSoup, TerrainError> {
    let name = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "obj" => read_obj(&read_text(source, path)?, &name),
        "stl" => read_stl(
            &source.read(path).map_err(|e| ReadError::new(path, e))?,
            &name,
        ),
        _ => Err(FileError {
            file: name,
            line: 0,
            column: 0,
            field: "mesh.file".into(),
            message: "a mesh file must end in .obj or .stl".into(),
        }
        .into()),
    }
}

fn slopes(cx: &Ctx<'_>, s: Spanned<RawSlopes>) -> Result<SlopeRun, TerrainError> {
    let span = s.span();
    let s = s.into_inner();
    let mut pieces = Vec::with_capacity(s.piece.len());
    if s.piece.is_empty() {
        return Err(cx.err(
            &span,
            "slopes.piece",
            "a slope run needs at least one [[slopes.piece]]",
        ));
    }
    cx.at_most(&s.piece, MAX_SLOPE_PIECES, "slopes.piece", "a slope run")?;
    for (i, p) in s.piece.iter().enumerate() {
        let ps = p.span();
        let p = p.get_ref();
        if !(p.length.is_finite() && p.length > 0.0) {
            return Err(cx.err(
                &ps,
                format!("slopes.piece[{i}].length"),
                format!("must be positive, got {}", p.length),
            ));
        }
        if !(p.inclination_deg.is_finite() && p.inclination_deg.abs() < 90.0) {
            return Err(cx.err(
                &ps,
                format!("slopes.piece[{i}].inclination_deg"),
                format!(
                    "must lie strictly between -90 and 90, got {}",
                    p.inclination_deg
                ),
            ));
        }
        pieces.push(SlopePiece::degrees(p.inclination_deg, p.length));
    }
    SlopeRun::new(
        Vector3::from(s.start.unwrap_or([0.0; 3])),
        s.heading_deg.unwrap_or(0.0).to_radians(),
        s.width,
        pieces,
    )
    .map_err(|e| cx.wrap(&span, "slopes", e))
}

fn cylinders(cx: &Ctx<'_>, c: Spanned<RawCylinders>) -> Result<CylinderField, TerrainError> {
    let span = c.span();
    let c = c.into_inner();
    cx.at_most(
        &c.cylinder,
        MAX_CYLINDERS,
        "cylinders.cylinder",
        "a cylinder field",
    )?;
    if let Some(r) = c.radius
        && !(r.is_finite() && r > 0.0)
    {
        return Err(cx.err(
            &span,
            "cylinders.radius",
            format!("must be positive, got {r}"),
        ));
    }
    let radius_of = |i: usize, ps: &Range<usize>, r: Option<f64>| -> Result<f64, TerrainError> {
        match r.or(c.radius) {
            Some(r) if r.is_finite() && r > 0.0 => Ok(r),
            Some(r) => Err(cx.err(
                ps,
                format!("cylinders.cylinder[{i}].radius"),
                format!("must be positive, got {r}"),
            )),
            None => Err(cx.err(
                ps,
                format!("cylinders.cylinder[{i}].radius"),
                "missing: give it here or as cylinders.radius",
            )),
        }
    };
    let check_incl = |i: usize, ps: &Range<usize>, a: f64| -> Result<f64, TerrainError> {
        if a.is_finite() && (0.0..90.0).contains(&a) {
            Ok(a.to_radians())
        } else {
            Err(cx.err(
                ps,
                format!("cylinders.cylinder[{i}].inclination_deg"),
                format!("must lie in [0, 90), got {a}"),
            ))
        }
    };
    if let Some(arc) = &c.arc {
        let a = Arc::from_start(
            Vector2::from(arc.start),
            arc.heading_deg.to_radians(),
            arc.radius,
            arc.sweep_deg.to_radians(),
        );
        let mut list = Vec::with_capacity(c.cylinder.len());
        for (i, p) in c.cylinder.iter().enumerate() {
            let ps = p.span();
            let p = p.get_ref();
            let need = |what: &str| {
                cx.err(
                    &ps,
                    format!("cylinders.cylinder[{i}].{what}"),
                    "missing (required when [cylinders.arc] is given)",
                )
            };
            if p.center.is_some() || p.facing_deg.is_some() {
                return Err(cx.err(&ps, format!("cylinders.cylinder[{i}]"), "with [cylinders.arc], place cylinders by side/arc_deg/faces, not center/facing_deg"));
            }
            list.push(ArcCylinder {
                side: match p.side.ok_or_else(|| need("side"))? {
                    RawSide::Left => Side::Left,
                    RawSide::Right => Side::Right,
                },
                arc_angle: p.arc_deg.ok_or_else(|| need("arc_deg"))?.to_radians(),
                central_height: p.central_height,
                inclination: check_incl(i, &ps, p.inclination_deg)?,
                facing: match p.faces.ok_or_else(|| need("faces"))? {
                    RawFacing::Inward => Facing::Inward,
                    RawFacing::Outward => Facing::Outward,
                    RawFacing::Forward => Facing::Forward,
                    RawFacing::Backward => Facing::Backward,
                },
                radius: radius_of(i, &ps, p.radius)?,
            });
        }
        CylinderField::on_arc(a, arc.lateral_offset, c.ground, &list)
            .map_err(|e| cx.wrap(&span, "cylinders", e))
    } else {
        let mut list = Vec::with_capacity(c.cylinder.len());
        for (i, p) in c.cylinder.iter().enumerate() {
            let ps = p.span();
            let p = p.get_ref();
            if p.side.is_some() || p.arc_deg.is_some() || p.faces.is_some() {
                return Err(cx.err(
                    &ps,
                    format!("cylinders.cylinder[{i}]"),
                    "side/arc_deg/faces need a [cylinders.arc]",
                ));
            }
            let need = |what: &str| {
                cx.err(
                    &ps,
                    format!("cylinders.cylinder[{i}].{what}"),
                    "missing (required without [cylinders.arc])",
                )
            };
            list.push(SlopedCylinder {
                center: Vector2::from(p.center.ok_or_else(|| need("center"))?),
                radius: radius_of(i, &ps, p.radius)?,
                central_height: p.central_height,
                inclination: check_incl(i, &ps, p.inclination_deg)?,
                facing: p.facing_deg.ok_or_else(|| need("facing_deg"))?.to_radians(),
            });
        }
        CylinderField::new(c.ground, list).map_err(|e| cx.wrap(&span, "cylinders", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::Surface;

    fn parse(src: &str) -> Result<Terrain, TerrainError> {
        Terrain::from_toml_str(src, "t.toml", Path::new("."))
    }

    #[test]
    fn errors_name_file_field_and_line() {
        let e =
            parse("[slopes]\nwidth = 1.0\n\n[[slopes.piece]]\ninclination_deg = 5\nlenght = 0.3\n")
                .unwrap_err();
        match e {
            TerrainError::File(FileError {
                file, line, field, ..
            }) => {
                assert_eq!(
                    (file.as_str(), line, field.as_str()),
                    ("t.toml", 6, "lenght")
                );
            }
            other => panic!("{other}"),
        }
        let e =
            parse("[slopes]\nwidth = 1.0\n\n[[slopes.piece]]\ninclination_deg = 5\n").unwrap_err();
        assert!(
            matches!(&e, TerrainError::File(FileError { field, line: 4, .. }) if field == "length"),
            "{e}"
        );
        let e =
            parse("[slopes]\nwidth = 1.0\n[[slopes.piece]]\ninclination_deg = 5\nlength = -0.3\n")
                .unwrap_err();
        assert!(
            matches!(&e, TerrainError::File(FileError { field, line: 3, .. }) if field == "slopes.piece[0].length"),
            "{e}"
        );
        let e = parse("[flat]\nheight = \"low\"\n").unwrap_err();
        assert!(
            matches!(&e, TerrainError::File(FileError { field, line: 2, .. }) if field == "height"),
            "{e}"
        );
        assert!(parse("").is_err());
        assert!(parse("[flat]\n[slopes]\nwidth = 1\npiece = []\n").is_err());
        let e = parse("[cylinders]\nradius = 0.2\n[cylinders.arc]\nstart = [0, 0]\nheading_deg = 0\nradius = 3\nsweep_deg = 60\nlateral_offset = 0.1\n[[cylinders.cylinder]]\nside = \"middle\"\narc_deg = 5\nfaces = \"inward\"\ncentral_height = 0.1\ninclination_deg = 5\n").unwrap_err();
        assert!(
            matches!(&e, TerrainError::File(FileError { line: 10, .. })),
            "{e}"
        );
    }

    #[test]
    fn counts_and_grid_sizes_beyond_their_bounds_name_the_field() {
        let field_of = |src: &str| match parse(src) {
            Err(TerrainError::File(FileError { field, .. })) => field,
            Err(other) => panic!("not a file error: {other}"),
            Ok(_) => panic!("accepted"),
        };
        let grid =
            "[heightfield]\norigin = [0, 0]\nspacing = [1e-9, 0.1]\nheights = [[0, 0], [0, 0]]\n";
        assert_eq!(field_of(grid), "heightfield.spacing.x");
        let piece = "[[slopes.piece]]\ninclination_deg = 0\nlength = 0.1\n";
        let run = format!(
            "[slopes]\nwidth = 1\n{}",
            piece.repeat(MAX_SLOPE_PIECES + 1)
        );
        assert_eq!(field_of(&run), "slopes.piece");
        let cylinder = "[[cylinders.cylinder]]\ncenter = [0, 0]\nfacing_deg = 0\ncentral_height = 0.1\ninclination_deg = 0\n";
        let field = format!(
            "[cylinders]\nradius = 0.2\n{}",
            cylinder.repeat(MAX_CYLINDERS + 1)
        );
        assert_eq!(field_of(&field), "cylinders.cylinder");
    }

    #[test]
    fn a_flat_file_is_flat() {
        let t = parse("name = \"g\"\n[flat]\nheight = -0.5\n").unwrap();
        assert!((t.height_at(10.0, 3.0).unwrap() + 0.5).abs() < 1e-12);
    }
}
