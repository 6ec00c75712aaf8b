//! The scenario's grasp block as text: the `[grasp]` tables between the
//! `# BEGIN grasp` and `# END grasp` lines, written so that the rest of the
//! file stays byte for byte. A scenario without the markers (one that
//! inherits its grasp from the file it `extends`, say) gets the block
//! appended, which overrides the inherited one.

use std::fmt::Write;

use palpate_geometry::math::Pose;

use crate::scenario::JointTable;

/// The line that opens the block.
pub const BEGIN: &str = "# BEGIN grasp";
/// The line that closes it.
pub const END: &str = "# END grasp";

/// The block's text for a palm pose and the two finger tables.
#[must_use]
pub fn render(object_from_palm: &Pose, pregrasp: &JointTable, grasp: &JointTable) -> String {
    let t = object_from_palm.translation.vector;
    // `+ 0.0` turns a negative zero into a positive one for stable text.
    let (roll, pitch, yaw) = object_from_palm.rotation.euler_angles();
    let (roll, pitch, yaw) = (roll + 0.0, pitch + 0.0, yaw + 0.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{BEGIN}: written by `palpate grasp --write` (docs/grasp.md); do not edit by hand."
    );
    let _ = writeln!(out, "[grasp]");
    let _ = writeln!(
        out,
        "object_from_palm = {{ xyz = [{:.7}, {:.7}, {:.7}], rpy = [{:.7}, {:.7}, {:.7}] }}",
        t.x + 0.0,
        t.y + 0.0,
        t.z + 0.0,
        roll,
        pitch,
        yaw
    );
    for (table, joints) in [("pregrasp", pregrasp), ("grasp", grasp)] {
        let _ = writeln!(out, "\n[grasp.{table}]");
        for (name, v) in joints {
            let _ = writeln!(out, "{name} = {:.7}", v + 0.0);
        }
    }
    let _ = writeln!(out, "{END}");
    out
}

/// `text` with its block replaced by `block`, or `block` appended when it
/// has none.
///
/// # Errors
/// When the markers are out of order or only one is present.
pub fn replace(text: &str, block: &str) -> Result<String, String> {
    match (text.find(BEGIN), text.find(END)) {
        (Some(begin), Some(end)) if begin < end => {
            let end_of_line = text[end..].find('\n').map_or(text.len(), |i| end + i + 1);
            Ok(format!("{}{block}{}", &text[..begin], &text[end_of_line..]))
        }
        (None, None) => {
            let separator = if text.is_empty() || text.ends_with("\n\n") {
                ""
            } else if text.ends_with('\n') {
                "\n"
            } else {
                "\n\n"
            };
            Ok(format!("{text}{separator}{block}"))
        }
        _ => Err(format!(
            "the `{BEGIN}` and `{END}` lines are not a pair in this order"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block() -> String {
        let mut pregrasp = JointTable::new();
        pregrasp.insert("a".into(), 0.5);
        let mut grasp = JointTable::new();
        grasp.insert("a".into(), 0.75);
        render(&Pose::identity(), &pregrasp, &grasp)
    }

    #[test]
    fn the_block_parses_as_the_grasp_tables() {
        let table: toml::Table = block().parse().expect("TOML");
        let grasp = table["grasp"].as_table().expect("a table");
        assert_eq!(grasp["grasp"]["a"].as_float(), Some(0.75));
        assert_eq!(grasp["pregrasp"]["a"].as_float(), Some(0.5));
    }

    #[test]
    fn the_rest_of_the_file_stays_byte_for_byte() {
        let text = format!("seed = 1\n# before\n{}# after\n[x]\ny = 2\n", block());
        let new = block().replace("0.7500000", "0.8000000");
        let replaced = replace(&text, &new).expect("a pair");
        assert_eq!(
            replaced,
            format!("seed = 1\n# before\n{new}# after\n[x]\ny = 2\n")
        );
    }

    #[test]
    fn a_file_without_the_block_gets_it_appended() {
        let replaced = replace("extends = \"a.toml\"\n", &block()).expect("appended");
        assert!(replaced.starts_with("extends = \"a.toml\"\n\n# BEGIN grasp"));
        assert!(replace("# END grasp\n# BEGIN grasp\n", &block()).is_err());
    }
}
