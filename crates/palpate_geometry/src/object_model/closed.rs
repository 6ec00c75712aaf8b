//! The closedness check behind `ObjectModel::from_mesh`: a signed distance
//! only has a meaningful sign on a closed, consistently oriented surface, so
//! an open or inside-out mesh is rejected with the edge that proves it.

use std::path::Path;

use crate::math::Real;
use crate::mesh::{MeshError, TriangleMesh};
use crate::topology::edge_topology;

/// Checks that `mesh` is closed and consistently oriented
/// ([`edge_topology`], vertices merged by position) and that the enclosed
/// volume is positive (faces point outwards).
pub(crate) fn check_closed_and_oriented(
    mesh: &TriangleMesh,
    origin: &Path,
) -> Result<(), MeshError> {
    let invalid = |reason: String| MeshError::Invalid {
        path: origin.to_path_buf(),
        reason,
    };
    edge_topology(mesh).map_err(|e| invalid(e.to_string()))?;
    let volume: Real = mesh.signed_volume();
    if volume <= 0.0 {
        return Err(invalid(format!(
            "enclosed volume {volume:e} m^3 is not positive: faces point inwards"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Point3;

    fn tetrahedron() -> TriangleMesh {
        TriangleMesh {
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
        }
    }

    #[test]
    fn closed_tetrahedron_passes() {
        check_closed_and_oriented(&tetrahedron(), Path::new("<memory>")).unwrap();
    }

    #[test]
    fn open_mesh_is_rejected_with_the_file() {
        let mut mesh = tetrahedron();
        mesh.triangles.pop();
        let err = check_closed_and_oriented(&mesh, Path::new("open.obj")).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("open.obj") && text.contains("not closed"),
            "{text}"
        );
    }

    #[test]
    fn inside_out_mesh_is_rejected() {
        let mut mesh = tetrahedron();
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
        let err = check_closed_and_oriented(&mesh, Path::new("<memory>")).unwrap_err();
        assert!(err.to_string().contains("inwards"), "{err}");
    }

    #[test]
    fn flipped_face_is_rejected() {
        let mut mesh = tetrahedron();
        mesh.triangles[0].swap(1, 2);
        assert!(check_closed_and_oriented(&mesh, Path::new("<memory>")).is_err());
    }

    #[test]
    fn duplicated_vertices_still_count_as_closed() {
        // Split every triangle onto its own three vertices, as an OBJ with
        // per-face normals loads.
        let solid = tetrahedron();
        let mut split = TriangleMesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
        };
        for t in &solid.triangles {
            let base = split.vertices.len() as u32;
            split
                .vertices
                .extend(t.iter().map(|&i| solid.vertices[i as usize]));
            split.triangles.push([base, base + 1, base + 2]);
        }
        check_closed_and_oriented(&split, Path::new("<memory>")).unwrap();
    }
}
