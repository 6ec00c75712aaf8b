//! The mug task's topology rule: the shared closed-and-oriented check of
//! `palpate_geometry::topology`, plus no unused vertices (harmless for a
//! signed distance, but a generated mesh should not carry strays). The mug
//! task refuses to write a mesh that fails it; its tests use it too. The
//! generated meshes' tests (mug, bottle) also share the self-intersection
//! check here, which the objects task (`cargo xtask objects`) also runs
//! before it writes a mesh, and [`compact`], which drops the vertices that
//! the generators' cut-out patches leave unused.

use palpate_geometry::math::Vector3;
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

/// Pairs of triangles that share no vertex and whose interiors cross
/// (an edge of one passes through the other).
pub fn self_intersections(mesh: &TriangleMesh) -> Vec<(usize, usize)> {
    let tri = |t: usize| mesh.triangles[t].map(|i| mesh.vertices[i as usize].coords);
    let aabb = |t: usize| {
        let [a, b, c] = tri(t);
        (a.inf(&b).inf(&c), a.sup(&b).sup(&c))
    };
    let boxes: Vec<_> = (0..mesh.triangles.len()).map(aabb).collect();
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x));
    let mut hits = Vec::new();
    for (ia, &a) in order.iter().enumerate() {
        for &b in &order[ia + 1..] {
            if boxes[b].0.x > boxes[a].1.x {
                break;
            }
            let overlap =
                (0..3).all(|d| boxes[a].0[d] <= boxes[b].1[d] && boxes[b].0[d] <= boxes[a].1[d]);
            let shares = mesh.triangles[a]
                .iter()
                .any(|i| mesh.triangles[b].contains(i));
            if overlap && !shares && triangles_cross(tri(a), tri(b)) {
                hits.push((a, b));
            }
        }
    }
    hits
}

fn triangles_cross(a: [Vector3<f64>; 3], b: [Vector3<f64>; 3]) -> bool {
    (0..3).any(|i| segment_hits(a[i], a[(i + 1) % 3], b))
        || (0..3).any(|i| segment_hits(b[i], b[(i + 1) % 3], a))
}

/// Moller-Trumbore on the segment `p -> q`, strictly inside both.
fn segment_hits(p: Vector3<f64>, q: Vector3<f64>, t: [Vector3<f64>; 3]) -> bool {
    let d = q - p;
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let h = d.cross(&e2);
    let det = e1.dot(&h);
    if det.abs() < 1e-18 {
        return false;
    }
    let s = p - t[0];
    let u = s.dot(&h) / det;
    let qv = s.cross(&e1);
    let v = d.dot(&qv) / det;
    let w = e2.dot(&qv) / det;
    let eps = 1e-9;
    u > eps && v > eps && u + v < 1.0 - eps && w > eps && w < 1.0 - eps
}

/// Drops vertices no triangle uses and renumbers the rest in order.
pub fn compact(mesh: TriangleMesh) -> TriangleMesh {
    let mut used = vec![false; mesh.vertices.len()];
    for t in &mesh.triangles {
        for &i in t {
            used[i as usize] = true;
        }
    }
    let mut new_index = vec![u32::MAX; mesh.vertices.len()];
    let mut vertices = Vec::with_capacity(mesh.vertices.len());
    for (i, p) in mesh.vertices.iter().enumerate() {
        if used[i] {
            new_index[i] = vertices.len() as u32;
            vertices.push(*p);
        }
    }
    let triangles = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| new_index[i as usize]))
        .collect();
    TriangleMesh {
        vertices,
        triangles,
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
