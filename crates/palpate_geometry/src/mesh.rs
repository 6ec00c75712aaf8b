//! Triangle meshes: loading from OBJ and STL, writing OBJ, and the parry
//! `TriMesh` used for exact distance and ray queries.

use std::path::{Path, PathBuf};

use crate::convert::point_to_glam;
use crate::math::{Point3, Real, Vector3};
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

/// Why a mesh could not be loaded or used. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read or parsed.
    #[error("{path}: cannot read mesh: {reason}")]
    Read {
        /// The mesh file.
        path: PathBuf,
        /// What the parser or the file system said.
        reason: String,
    },
    /// The file has an extension palpate does not load.
    #[error("{path}: unsupported mesh format (expected .obj or .stl)")]
    UnsupportedFormat {
        /// The mesh file.
        path: PathBuf,
    },
    /// The mesh is empty, references missing vertices, or holds NaN.
    #[error("{path}: invalid mesh: {reason}")]
    Invalid {
        /// The mesh file, or `<memory>` for a mesh built in code.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// The OBJ text with only what a [`TriangleMesh`] holds: texture
/// coordinates and normals (`vt`, `vn` lines and the `/vt/vn` parts of face
/// corners) are dropped. tobj 4 multiplies a corner's texture or normal
/// index without overflow checks (a panic with debug assertions, a wrong
/// index without: fuzz/regressions/obj); positions and faces are unchanged.
fn positions_and_faces(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vt" | "vn") => continue,
            Some("f") => {
                out.push('f');
                for corner in words {
                    out.push(' ');
                    out.push_str(corner.split('/').next().unwrap_or(corner));
                }
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}

/// The mesh file formats palpate reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (text).
    Obj,
    /// STL, ASCII or binary.
    Stl,
}

/// An indexed triangle mesh, counter-clockwise faces seen from outside.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m).
    pub vertices: Vec<Point3<Real>>,
    /// Vertex indices of each triangle, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Checks that the mesh is non-empty, indices are in range and
    /// coordinates finite. `origin` names the file in the error.
    pub fn validate(&self, origin: &Path) -> Result<(), MeshError> {
        let invalid = |reason: String| MeshError::Invalid {
            path: origin.to_path_buf(),
            reason,
        };
        if self.vertices.is_empty() || self.triangles.is_empty() {
            return Err(invalid("no triangles".into()));
        }
        if let Some(i) = self
            .vertices
            .iter()
            .position(|v| !v.coords.iter().all(|c| c.is_finite()))
        {
            return Err(invalid(format!("vertex {i} is not finite")));
        }
        let n = self.vertices.len() as u64;
        if let Some(t) = self
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| u64::from(i) >= n))
        {
            return Err(invalid(format!(
                "triangle {t} references a vertex beyond {n}"
            )));
        }
        Ok(())
    }

    /// Loads a mesh from an `.obj` or `.stl` file (by extension).
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match ext.as_deref() {
            Some("obj") => MeshFormat::Obj,
            Some("stl") => MeshFormat::Stl,
            _ => {
                return Err(MeshError::UnsupportedFormat {
                    path: path.to_path_buf(),
                });
            }
        };
        let bytes = std::fs::read(path).map_err(|e| MeshError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_bytes(&bytes, format, path)
    }

    /// Parses and checks a mesh held in memory (what [`Self::load`] does
    /// after reading the file; the fuzz targets call it directly). `origin`
    /// names the file in errors; an OBJ's material libraries are not read.
    pub fn from_bytes(bytes: &[u8], format: MeshFormat, origin: &Path) -> Result<Self, MeshError> {
        let mesh = match format {
            MeshFormat::Obj => Self::parse_obj(bytes, origin)?,
            MeshFormat::Stl => Self::parse_stl(bytes, origin)?,
        };
        mesh.validate(origin)?;
        Ok(mesh)
    }

    fn parse_obj(bytes: &[u8], origin: &Path) -> Result<Self, MeshError> {
        let text = std::str::from_utf8(bytes).map_err(|e| MeshError::Read {
            path: origin.to_path_buf(),
            reason: format!("not UTF-8 text: {e}"),
        })?;
        let geometry = positions_and_faces(text);
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        // Materials are never used: a missing library is no error.
        let (models, _) = tobj::load_obj_buf(&mut std::io::Cursor::new(geometry), &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map_err(|e| MeshError::Read {
            path: origin.to_path_buf(),
            reason: e.to_string(),
        })?;
        let mut mesh = Self {
            vertices: Vec::new(),
            triangles: Vec::new(),
        };
        for model in models {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend(
                model
                    .mesh
                    .positions
                    .chunks_exact(3)
                    .map(|p| Point3::new(Real::from(p[0]), Real::from(p[1]), Real::from(p[2]))),
            );
            mesh.triangles.extend(
                model
                    .mesh
                    .indices
                    .chunks_exact(3)
                    .map(|t| [base + t[0], base + t[1], base + t[2]]),
            );
        }
        Ok(mesh)
    }

    fn parse_stl(bytes: &[u8], origin: &Path) -> Result<Self, MeshError> {
        let stl =
            stl_io::read_stl(&mut std::io::Cursor::new(bytes)).map_err(|e| MeshError::Read {
                path: origin.to_path_buf(),
                reason: e.to_string(),
            })?;
        Ok(Self {
            vertices: stl
                .vertices
                .iter()
                .map(|v| Point3::new(Real::from(v[0]), Real::from(v[1]), Real::from(v[2])))
                .collect(),
            triangles: stl
                .faces
                .iter()
                .map(|f| f.vertices.map(|i| i as u32))
                .collect(),
        })
    }

    /// The mesh as Wavefront OBJ text (`v` and 1-based `f` lines), with
    /// vertices printed to 0.1 um so files are stable and diffable.
    #[must_use]
    pub fn to_obj_string(&self, header: &str) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        for line in header.lines() {
            let _ = writeln!(out, "# {line}");
        }
        for v in &self.vertices {
            let _ = writeln!(out, "v {:.7} {:.7} {:.7}", v.x, v.y, v.z);
        }
        for t in &self.triangles {
            let _ = writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        out
    }

    /// The outward unit normal of triangle `t` (zero for a degenerate one).
    #[must_use]
    pub fn triangle_normal(&self, t: usize) -> Vector3<Real> {
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize]);
        (b - a)
            .cross(&(c - a))
            .try_normalize(0.0)
            .unwrap_or_else(Vector3::zeros)
    }

    /// The enclosed volume (m^3) by the divergence theorem: positive for a
    /// closed mesh whose faces point outwards.
    #[must_use]
    pub fn signed_volume(&self) -> Real {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// The centre of the enclosed volume by the divergence theorem
    /// (tetrahedra from the vertex mean, which keeps the sum well
    /// conditioned far from the origin); the vertex mean for a mesh that
    /// encloses no volume (open or flat). The one mesh centroid of the
    /// workspace: the object model's, and the testbed's grasp torques'.
    #[must_use]
    pub fn volume_centroid(&self) -> Point3<Real> {
        let reference = self
            .vertices
            .iter()
            .fold(Vector3::zeros(), |acc, v| acc + v.coords)
            / self.vertices.len().max(1) as Real;
        let mut volume = 0.0;
        let mut moment = Vector3::zeros();
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.vertices[i as usize].coords - reference);
            let v = a.dot(&b.cross(&c)) / 6.0;
            volume += v;
            moment += (a + b + c) * (v / 4.0);
        }
        if volume.abs() > 1e-15 {
            Point3::from(reference + moment / volume)
        } else {
            Point3::from(reference)
        }
    }

    /// The largest distance from `centre` to a vertex (m).
    #[must_use]
    pub fn radius_about(&self, centre: &Point3<Real>) -> Real {
        self.vertices
            .iter()
            .map(|v| (v - centre).norm())
            .fold(0.0, Real::max)
    }

    /// Axis-aligned bounds `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Point3<Real>, Point3<Real>) {
        let mut lo = Point3::from([Real::INFINITY; 3]);
        let mut hi = Point3::from([Real::NEG_INFINITY; 3]);
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        (lo, hi)
    }

    /// The mesh as a parry `TriMesh` with pseudo-normals, so that
    /// point queries with `solid = true` tell inside from outside.
    pub fn to_parry(&self, origin: &Path) -> Result<TriMesh, MeshError> {
        self.validate(origin)?;
        let vertices = self.vertices.iter().map(point_to_glam).collect();
        TriMesh::with_flags(
            vertices,
            self.triangles.clone(),
            TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES,
        )
        .map_err(|e| MeshError::Invalid {
            path: origin.to_path_buf(),
            reason: format!("{e:?}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_with_a_huge_texture_index_is_an_error_not_an_overflow() {
        // Found by the obj fuzz target (fuzz/regressions/obj): tobj computed
        // `vt * 2` of this index without overflow checks.
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/9223372036854775807 2/1 3/1\n";
        let mesh = TriangleMesh::from_bytes(text.as_bytes(), MeshFormat::Obj, Path::new("t.obj"))
            .expect("the texture coordinates are ignored");
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
        let regression = include_bytes!(
            "../../../fuzz/regressions/obj/crash-c2fa7481d6db95311dc824ae21d5f51774bc3d55"
        );
        let _ = TriangleMesh::from_bytes(regression, MeshFormat::Obj, Path::new("crash.obj"));
    }

    /// A unit cube with a corner at the origin, faces outward (written
    /// out here: the object model's primitives build on this module).
    pub(crate) fn cube() -> TriangleMesh {
        let vertices = (0..8)
            .map(|i| Point3::new(f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2)))
            .collect();
        // Two triangles per face, counter-clockwise seen from outside: the
        // faces z = 0, z = 1, y = 0, y = 1, x = 0 and x = 1.
        let triangles = vec![
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ];
        TriangleMesh {
            vertices,
            triangles,
        }
    }

    #[test]
    fn cube_volume_is_one() {
        assert!((cube().signed_volume() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn obj_round_trip() {
        let dir = std::env::temp_dir().join(format!("palpate_mesh_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cube.obj");
        std::fs::write(&path, cube().to_obj_string("unit cube")).unwrap();
        let back = TriangleMesh::load(&path).unwrap();
        assert_eq!(back.triangles.len(), 12);
        assert!((back.signed_volume() - 1.0).abs() < 1e-9);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_file_names_the_path() {
        let err = TriangleMesh::load(Path::new("/nonexistent/mug.obj")).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/mug.obj"));
    }

    #[test]
    fn parry_trimesh_tells_inside_from_outside() {
        use parry3d_f64::query::PointQuery;
        let mesh = cube().to_parry(Path::new("<memory>")).unwrap();
        let inside = mesh.project_local_point(parry3d_f64::math::Vector::new(0.5, 0.5, 0.5), true);
        assert!(inside.is_inside);
        let outside = mesh.project_local_point(parry3d_f64::math::Vector::new(1.5, 0.5, 0.5), true);
        assert!(!outside.is_inside);
    }
}
