//! The parameters as a scenario file writes them: TOML sections with
//! defaults for what is left out and errors for misspelt fields.

use palpate_geometry::object_model::SdfOptions;
use palpate_observation::{JVariant, ObservationParams};

#[test]
fn observation_params_parse_with_defaults() {
    let params: ObservationParams = toml::from_str(
        r#"
        eta = 0.5
        j_variant = "authors_code"
        "#,
    )
    .unwrap();
    assert_eq!(params.eta, 0.5);
    assert_eq!(params.lambda, 1.0);
    assert_eq!(params.j_variant, JVariant::AuthorsCode);
    params.validate().unwrap();
}

#[test]
fn misspelt_fields_are_errors() {
    let err = toml::from_str::<ObservationParams>("d_max = 0.2").unwrap_err();
    assert!(err.to_string().contains("d_max"), "{err}");
    assert!(toml::from_str::<ObservationParams>(r#"j_variant = "paper_form""#).is_err());
    // Sensors are the robot's pads (`[[robot.chains]] pad`), not observation
    // parameters.
    assert!(toml::from_str::<ObservationParams>("sensors = []").is_err());
    assert!(toml::from_str::<SdfOptions>("cell = 0.003").is_err());
}

#[test]
fn sdf_options_parse_with_defaults() {
    let options: SdfOptions = toml::from_str("cell_size_m = 0.003").unwrap();
    assert_eq!(options.cell_size_m, 0.003);
    assert_eq!(options.margin_m, SdfOptions::default().margin_m);
}

#[test]
fn defaults_round_trip() {
    let text = toml::to_string(&ObservationParams::default()).unwrap();
    let back: ObservationParams = toml::from_str(&text).unwrap();
    assert_eq!(back, ObservationParams::default());
}
