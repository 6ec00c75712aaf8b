//! A fingerprint of the effective scenario, so that shards, resumed runs
//! and merges are only ever combined with runs of the same scenario.
//!
//! It hashes (64-bit FNV-1a) the scenario as serialised to JSON after every
//! `--set` and `extends`, with the robot's URDF and the object's mesh
//! replaced by a hash of their contents: the same scenario gives the same
//! fingerprint on any machine and from any checkout directory, and editing
//! the mesh changes it. FNV is not a cryptographic hash; it guards against
//! mistakes, not against an adversary.

use crate::scenario::Scenario;

/// 64-bit FNV-1a of `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The fingerprint of `scenario`, as 16 hex digits.
///
/// # Errors
/// When the URDF or the mesh cannot be read, naming the file.
pub fn scenario_fingerprint(scenario: &Scenario) -> Result<String, String> {
    let mut value = serde_json::to_value(scenario).map_err(|e| e.to_string())?;
    for (section, key, path) in [
        ("robot", "urdf", &scenario.robot.urdf),
        ("object", "mesh", &scenario.object.mesh),
    ] {
        let bytes =
            std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        value[section][key] = serde_json::Value::String(format!("{:016x}", fnv1a(&bytes)));
    }
    Ok(format!("{:016x}", fnv1a(value.to_string().as_bytes())))
}

#[cfg(test)]
mod tests {
    use super::{fnv1a, scenario_fingerprint};
    use crate::scenario::{PackagePath, Scenario};

    #[test]
    fn the_package_path_is_not_part_of_the_fingerprint() {
        // Where a machine keeps its ROS packages is not the scenario.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/justin_mug.toml");
        let mut scenario = Scenario::load(&path).unwrap();
        let before = scenario_fingerprint(&scenario).unwrap();
        scenario.package_path = PackagePath::with_dirs(["/opt/ros/share", "/ws/src"]);
        assert_eq!(scenario_fingerprint(&scenario).unwrap(), before);
    }

    #[test]
    fn fnv1a_known_answers() {
        // The published FNV-1a 64 test vectors.
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
