//! The edge topology of a triangle mesh: closed and consistently oriented
//! (every directed edge once, its reverse once), and the counts behind the
//! Euler characteristic and genus.
//!
//! Vertices are identified by their exact position rather than their index:
//! OBJ loaders duplicate a vertex for every distinct normal or texture
//! coordinate, which would otherwise make a closed mesh look open. One check
//! serves both the object model (a signed distance needs a closed surface)
//! and the mug generator (which also wants the genus).

use std::collections::HashMap;

use crate::mesh::TriangleMesh;

/// Why a mesh is not a closed, consistently oriented surface.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TopologyError {
    /// A triangle uses the same vertex (position) twice.
    #[error("triangle {triangle} has two identical vertices")]
    Degenerate {
        /// The triangle's index.
        triangle: usize,
    },
    /// A directed edge is used by more than one triangle (the surface folds
    /// over itself or two neighbours disagree on orientation).
    #[error(
        "edge {edge:?} is used twice in the same direction (triangle {triangle}): \
         the mesh is non-manifold or inconsistently oriented"
    )]
    DuplicateDirectedEdge {
        /// The edge `(from, to)`, as position-merged vertex numbers.
        edge: (u32, u32),
        /// The second triangle that uses it.
        triangle: usize,
    },
    /// A directed edge has no opposite: the surface has a hole there.
    #[error("edge {edge:?} has no opposite half-edge: the mesh is not closed")]
    Boundary {
        /// The edge `(from, to)`, as position-merged vertex numbers (the
        /// smallest such edge, so the report does not depend on hash order).
        edge: (u32, u32),
    },
}

/// Counts of a closed mesh, over distinct vertex positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology {
    /// Distinct vertex positions used by some triangle.
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Triangles.
    pub faces: usize,
    /// The index of the first vertex whose position no triangle uses, if
    /// any (harmless for a signed distance, untidy in a generated mesh).
    pub first_unused_vertex: Option<usize>,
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

/// Checks that every directed edge of `mesh` appears exactly once and its
/// reverse exactly once (closed, 2-manifold edges, consistent orientation)
/// and returns the counts. Says nothing about the orientation's sign: see
/// [`TriangleMesh::signed_volume`].
pub fn edge_topology(mesh: &TriangleMesh) -> Result<Topology, TopologyError> {
    let mut by_position: HashMap<[u64; 3], u32> = HashMap::with_capacity(mesh.vertices.len());
    let canonical: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|v| {
            // -0.0 and 0.0 are the same place.
            let key = [v.x, v.y, v.z].map(|c| (c + 0.0).to_bits());
            let next = by_position.len() as u32;
            *by_position.entry(key).or_insert(next)
        })
        .collect();
    let mut used = vec![false; by_position.len()];
    let mut directed: HashMap<(u32, u32), usize> = HashMap::with_capacity(mesh.triangles.len() * 3);
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|i| canonical[i as usize]);
        if a == b || b == c || a == c {
            return Err(TopologyError::Degenerate { triangle: t });
        }
        for edge in [(a, b), (b, c), (c, a)] {
            used[edge.0 as usize] = true;
            if directed.insert(edge, t).is_some() {
                return Err(TopologyError::DuplicateDirectedEdge { edge, triangle: t });
            }
        }
    }
    let mut edges: Vec<_> = directed.keys().copied().collect();
    edges.sort_unstable();
    if let Some(&edge) = edges
        .iter()
        .find(|&&(a, b)| !directed.contains_key(&(b, a)))
    {
        return Err(TopologyError::Boundary { edge });
    }
    Ok(Topology {
        vertices: used.iter().filter(|&&u| u).count(),
        edges: directed.len() / 2,
        faces: mesh.triangles.len(),
        first_unused_vertex: canonical.iter().position(|&c| !used[c as usize]),
    })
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
    fn tetrahedron_is_a_closed_sphere() {
        let topo = edge_topology(&tetrahedron()).unwrap();
        assert_eq!((topo.vertices, topo.edges, topo.faces), (4, 6, 4));
        assert_eq!(topo.genus(), 0);
        assert_eq!(topo.first_unused_vertex, None);
    }

    #[test]
    fn a_missing_face_is_a_boundary() {
        let mut mesh = tetrahedron();
        mesh.triangles.pop();
        assert!(matches!(
            edge_topology(&mesh),
            Err(TopologyError::Boundary { .. })
        ));
    }

    #[test]
    fn a_flipped_face_is_caught() {
        let mut mesh = tetrahedron();
        mesh.triangles[0].swap(1, 2);
        assert!(matches!(
            edge_topology(&mesh),
            Err(TopologyError::DuplicateDirectedEdge { .. })
        ));
    }

    #[test]
    fn an_unused_vertex_is_reported_not_rejected() {
        let mut mesh = tetrahedron();
        mesh.vertices.push(Point3::new(5.0, 5.0, 5.0));
        let topo = edge_topology(&mesh).unwrap();
        assert_eq!(topo.first_unused_vertex, Some(4));
        assert_eq!(topo.euler_characteristic(), 2);
    }
}
