//! The mug task's topology rule: the shared closed-and-oriented check of
//! `palpate_geometry::topology`, plus no unused vertices (harmless for a
//! signed distance, but a generated mesh should not carry strays). The mug
//! task refuses to write a mesh that fails it; its tests use it too.

use palpate_geometry::mesh::TriangleMesh;
use palpate_geometry::topology::{Topology, TopologyError as EdgeError, edge_topology};

/// What is wrong with a generated mesh's topology, if anything.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TopologyError {
    /// Not closed or not consistently oriented.
    #[error(transparent)]
    Edges(#[from] EdgeError),
    /// A vertex is used by no triangle.
    #[error("vertex {vertex} is unused")]
    UnusedVertex {
        /// The vertex's index.
        vertex: usize,
    },
}

/// Checks that `mesh` is a closed, consistently oriented 2-manifold (edge
/// manifold) with no unused vertices, and returns its counts.
pub fn check_closed_oriented(mesh: &TriangleMesh) -> Result<Topology, TopologyError> {
    let topology = edge_topology(mesh)?;
    match topology.first_unused_vertex {
        Some(vertex) => Err(TopologyError::UnusedVertex { vertex }),
        None => Ok(topology),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::Point3;

    fn tetrahedron() -> TriangleMesh {
        TriangleMesh {
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        }
    }

    #[test]
    fn tetrahedron_is_a_closed_sphere() {
        let mesh = tetrahedron();
        let topo = check_closed_oriented(&mesh).unwrap();
        assert_eq!(topo.euler_characteristic(), 2);
        assert_eq!(topo.genus(), 0);
        assert!(mesh.signed_volume() > 0.0);
    }

    #[test]
    fn a_missing_face_is_a_boundary() {
        let mut mesh = tetrahedron();
        mesh.triangles.pop();
        assert!(matches!(
            check_closed_oriented(&mesh),
            Err(TopologyError::Edges(EdgeError::Boundary { .. }))
        ));
    }

    #[test]
    fn a_flipped_face_is_caught() {
        let mut mesh = tetrahedron();
        mesh.triangles[0].swap(1, 2);
        assert!(matches!(
            check_closed_oriented(&mesh),
            Err(TopologyError::Edges(
                EdgeError::DuplicateDirectedEdge { .. }
            ))
        ));
    }

    #[test]
    fn an_unused_vertex_is_caught() {
        let mut mesh = tetrahedron();
        mesh.vertices.push(Point3::new(5.0, 5.0, 5.0));
        assert_eq!(
            check_closed_oriented(&mesh),
            Err(TopologyError::UnusedVertex { vertex: 4 })
        );
    }
}
