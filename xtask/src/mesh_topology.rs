//! Topological checks of a triangle mesh: closed and consistently oriented
//! (every undirected edge is used by exactly two triangles, once in each
//! direction), and its Euler characteristic (hence genus). The mug task
//! refuses to write a mesh that fails them; its tests use them too.

use std::collections::HashMap;

use palpate_geometry::mesh::TriangleMesh;

/// What is wrong with a mesh's topology, if anything.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TopologyError {
    /// A directed edge is used by more than one triangle (the surface folds
    /// over itself or two neighbours disagree on orientation).
    DuplicateDirectedEdge {
        /// The edge `(from, to)`.
        edge: (u32, u32),
    },
    /// A directed edge has no opposite edge: the surface has a hole there.
    Boundary {
        /// The edge `(from, to)`.
        edge: (u32, u32),
    },
    /// A triangle uses the same vertex twice.
    Degenerate {
        /// The triangle's index.
        triangle: usize,
    },
    /// A vertex is used by no triangle.
    UnusedVertex {
        /// The vertex's index.
        vertex: usize,
    },
}

impl std::fmt::Display for TopologyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::DuplicateDirectedEdge { edge } => {
                write!(f, "edge {edge:?} is used twice in the same direction")
            }
            Self::Boundary { edge } => write!(f, "edge {edge:?} has no opposite (hole)"),
            Self::Degenerate { triangle } => write!(f, "triangle {triangle} repeats a vertex"),
            Self::UnusedVertex { vertex } => write!(f, "vertex {vertex} is unused"),
        }
    }
}

impl std::error::Error for TopologyError {}

/// Counts of a closed mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology {
    /// Vertices.
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Triangles.
    pub faces: usize,
}

impl Topology {
    /// `V - E + F`.
    #[must_use]
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
    }

    /// The genus of a closed connected orientable surface: `(2 - chi) / 2`.
    #[must_use]
    pub fn genus(&self) -> i64 {
        (2 - self.euler_characteristic()) / 2
    }
}

/// Checks that `mesh` is a closed, consistently oriented 2-manifold (edge
/// manifold) with no unused vertices, and returns its counts.
pub fn check_closed_oriented(mesh: &TriangleMesh) -> Result<Topology, TopologyError> {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut used = vec![false; mesh.vertices.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(TopologyError::Degenerate { triangle: t });
        }
        for k in 0..3 {
            let edge = (tri[k], tri[(k + 1) % 3]);
            used[edge.0 as usize] = true;
            if directed.insert(edge, t).is_some() {
                return Err(TopologyError::DuplicateDirectedEdge { edge });
            }
        }
    }
    if let Some(vertex) = used.iter().position(|u| !u) {
        return Err(TopologyError::UnusedVertex { vertex });
    }
    // Sorted so the reported edge does not depend on hash order.
    let mut edges: Vec<_> = directed.keys().copied().collect();
    edges.sort_unstable();
    if let Some(&edge) = edges
        .iter()
        .find(|&&(a, b)| !directed.contains_key(&(b, a)))
    {
        return Err(TopologyError::Boundary { edge });
    }
    Ok(Topology {
        vertices: mesh.vertices.len(),
        edges: directed.len() / 2,
        faces: mesh.triangles.len(),
    })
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
            Err(TopologyError::Boundary { .. })
        ));
    }

    #[test]
    fn a_flipped_face_is_caught() {
        let mut mesh = tetrahedron();
        mesh.triangles[0].swap(1, 2);
        assert!(matches!(
            check_closed_oriented(&mesh),
            Err(TopologyError::DuplicateDirectedEdge { .. })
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
