//! The object shared by the observation tests: a 10 cm cube whose distances
//! are known in closed form.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};

/// A 10 cm cube centred on its frame's origin (top face at z = 0.05),
/// built once per test binary.
pub fn cube() -> Arc<ObjectModel> {
    static CUBE: OnceLock<Arc<ObjectModel>> = OnceLock::new();
    CUBE.get_or_init(|| {
        let options = SdfOptions {
            cell_size_m: 0.004,
            ..SdfOptions::default()
        };
        Arc::new(
            ObjectModel::from_mesh(primitives::cuboid([0.05; 3]), Path::new("<cube>"), &options)
                .unwrap(),
        )
    })
    .clone()
}
