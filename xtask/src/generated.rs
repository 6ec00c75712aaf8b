//! What every generated artefact of xtask shares: its parameters' lengths
//! checked positive, and the file written under the project root.

use std::path::Path;

use anyhow::{Context, bail};

/// Fails naming the first `(name, value)` that is not positive and finite.
pub fn require_positive(lengths: &[(&str, f64)]) -> anyhow::Result<()> {
    for &(name, v) in lengths {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} must be positive and finite, got {v}");
        }
    }
    Ok(())
}

/// Writes `text` to `out` (relative paths under the project root), creating
/// its directory, and prints `summary`.
pub fn write(out: &Path, text: &str, summary: &str) -> anyhow::Result<()> {
    let path = if out.is_absolute() {
        out.to_path_buf()
    } else {
        crate::workspace::project_root().join(out)
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {}: {summary}", path.display());
    Ok(())
}
