//! Point clouds, as a depth camera returns them, read and written as PLY.

use std::path::{Path, PathBuf};

use crate::math::{Point3, Pose, Real};
use ply_rs_bw::ply::{
    Addable, DefaultElement, ElementDef, Encoding, Ply, Property, PropertyDef, PropertyType,
    ScalarType,
};

/// Why a point cloud could not be read or written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum PointCloudError {
    /// The file could not be opened, read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The PLY file.
        path: PathBuf,
        /// What the file system or parser said.
        reason: String,
    },
    /// The file parsed but lacks a field or holds a bad value.
    #[error("{path}: field `{field}`: {reason}")]
    Field {
        /// The PLY file.
        path: PathBuf,
        /// The element or property at fault.
        field: String,
        /// What is wrong.
        reason: String,
    },
}

/// A set of 3-D points (m), in whatever frame its owner names.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// The points.
    pub points: Vec<Point3<Real>>,
}

impl PointCloud {
    /// A cloud from points.
    #[must_use]
    pub fn new(points: Vec<Point3<Real>>) -> Self {
        Self { points }
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when the cloud holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The cloud re-expressed through `a_from_b` (the cloud is in frame `b`).
    #[must_use]
    pub fn transformed(&self, a_from_b: &Pose) -> Self {
        Self::new(self.points.iter().map(|p| a_from_b * p).collect())
    }

    /// The centroid, or `None` for an empty cloud.
    #[must_use]
    pub fn centroid(&self) -> Option<Point3<Real>> {
        if self.points.is_empty() {
            return None;
        }
        let sum = self
            .points
            .iter()
            .fold(nalgebra::Vector3::zeros(), |s, p| s + p.coords);
        Some(Point3::from(sum / self.points.len() as Real))
    }

    /// Writes the cloud as binary little-endian PLY with `double` x, y, z.
    pub fn write_ply(&self, path: &Path) -> Result<(), PointCloudError> {
        let mut ply = Ply::<DefaultElement>::new();
        ply.header.encoding = Encoding::BinaryLittleEndian;
        ply.header.comments.push("palpate point cloud (m)".into());
        let mut vertex = ElementDef::new("vertex".into());
        for axis in ["x", "y", "z"] {
            vertex.properties.add(PropertyDef::new(
                axis.into(),
                PropertyType::Scalar(ScalarType::Double),
            ));
        }
        ply.header.elements.add(vertex);
        let rows = self
            .points
            .iter()
            .map(|p| {
                let mut e = DefaultElement::new();
                e.insert("x".into(), Property::Double(p.x));
                e.insert("y".into(), Property::Double(p.y));
                e.insert("z".into(), Property::Double(p.z));
                e
            })
            .collect();
        ply.payload.insert("vertex".into(), rows);
        let io = |e: std::io::Error| PointCloudError::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        };
        let mut file = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
        ply_rs_bw::writer::Writer::new()
            .write_ply(&mut file, &mut ply)
            .map_err(io)?;
        Ok(())
    }

    /// Reads the `vertex` element's x, y, z (float or double) of a PLY file,
    /// ASCII or binary. Other elements and properties are ignored.
    pub fn read_ply(path: &Path) -> Result<Self, PointCloudError> {
        let bytes = std::fs::read(path).map_err(|e| PointCloudError::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_ply_bytes(&bytes, path)
    }

    /// [`Self::read_ply`] of a file held in memory; `path` names it in
    /// errors (the fuzz targets call it directly).
    pub fn from_ply_bytes(bytes: &[u8], path: &Path) -> Result<Self, PointCloudError> {
        check_element_counts(bytes).map_err(|reason| PointCloudError::Io {
            path: path.to_path_buf(),
            reason,
        })?;
        let ply = ply_rs_bw::parser::Parser::<DefaultElement>::new()
            .read_ply(&mut std::io::Cursor::new(bytes))
            .map_err(|e| PointCloudError::Io {
                path: path.to_path_buf(),
                reason: e.to_string(),
            })?;
        let field_err = |field: &str, reason: String| PointCloudError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            reason,
        };
        let vertices = ply
            .payload
            .get("vertex")
            .ok_or_else(|| field_err("vertex", "no vertex element".into()))?;
        let mut points = Vec::with_capacity(vertices.len());
        for (i, v) in vertices.iter().enumerate() {
            let mut xyz = [0.0; 3];
            for (slot, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
                let value = match v.get(axis) {
                    Some(Property::Float(f)) => Real::from(*f),
                    Some(Property::Double(d)) => *d,
                    Some(_) => return Err(field_err(axis, format!("vertex {i}: not a float"))),
                    None => return Err(field_err(axis, format!("vertex {i}: missing"))),
                };
                if !value.is_finite() {
                    return Err(field_err(axis, format!("vertex {i}: not finite")));
                }
                *slot = value;
            }
            points.push(Point3::from(xyz));
        }
        Ok(Self::new(points))
    }
}

/// Checks the element counts of a PLY header against the data: every
/// element with a count must have a property, and the counts cannot exceed
/// the bytes after the header (an element takes at least one, in ASCII and
/// in binary). ply-rs reads a count of property-less elements without
/// consuming input, so `element vertex 149616095639580` alone filled memory
/// (fuzz/regressions/ply). A header it cannot read is left to ply-rs.
fn check_element_counts(bytes: &[u8]) -> Result<(), String> {
    let Some(end) = bytes
        .windows(b"end_header".len())
        .position(|w| w == b"end_header")
    else {
        return Ok(());
    };
    let header = String::from_utf8_lossy(&bytes[..end]);
    let data = (bytes.len() - end) as u128;
    let mut total: u128 = 0;
    let mut current: Option<(String, u128, usize)> = None;
    let finish = |element: Option<(String, u128, usize)>| match element {
        Some((name, count, 0)) if count > 0 => Err(format!(
            "element `{name}` declares {count} elements but no property"
        )),
        _ => Ok(()),
    };
    for line in header.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("element") => {
                finish(current.take())?;
                let name = words.next().unwrap_or("").to_owned();
                let Some(count) = words.next().and_then(|c| c.parse::<u128>().ok()) else {
                    continue;
                };
                total += count;
                if total > data {
                    return Err(format!(
                        "element `{name}` declares {count} elements, more than the {data} bytes \
                         after the header can hold"
                    ));
                }
                current = Some((name, count, 0));
            }
            Some("property") => {
                if let Some((_, _, properties)) = &mut current {
                    *properties += 1;
                }
            }
            _ => {}
        }
    }
    finish(current)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ply_declaring_more_elements_than_bytes_is_an_error_not_an_allocation() {
        // Found by the ply fuzz target (fuzz/regressions/ply): a count of
        // property-less elements that ply-rs read forever.
        let regression = include_bytes!(
            "../../../fuzz/regressions/ply/oom-2fe6ae11d88123447dc2bc38bdf5493347801769"
        );
        let err = PointCloud::from_ply_bytes(regression, Path::new("oom.ply")).unwrap_err();
        assert!(err.to_string().contains("149616095639580"), "{err}");
        let empty = b"ply\nformat ascii 1.0\nelement vertex 5\nend_header\n1\n2\n3\n4\n5\n";
        let err = PointCloud::from_ply_bytes(empty, Path::new("e.ply")).unwrap_err();
        assert!(err.to_string().contains("no property"), "{err}");
    }

    #[test]
    fn ply_round_trip_is_exact() {
        let cloud = PointCloud::new(vec![
            Point3::new(0.1, -0.2, 0.3),
            Point3::new(1e-9, 2.0, -3.5),
        ]);
        let path = std::env::temp_dir().join(format!("palpate_cloud_{}.ply", std::process::id()));
        cloud.write_ply(&path).unwrap();
        let back = PointCloud::read_ply(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(back, cloud);
    }

    #[test]
    fn missing_ply_names_the_path() {
        let err = PointCloud::read_ply(Path::new("/nonexistent/cloud.ply")).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/cloud.ply"));
    }
}
