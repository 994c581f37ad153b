//! The generated modelDescription.xml equals the reviewed golden copy
//! (refresh with `cargo xtask golden` and review the diff).

#[test]
fn model_description_matches_golden() {
    let golden = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/golden/VehiclePlant.xml"))
        .expect("golden file modelDescription/golden/VehiclePlant.xml (create it with `cargo xtask golden`)");
    let now = fmu_plant::model_description_xml();
    assert!(
        now == golden,
        "VehiclePlant's interface changed: review and run `cargo xtask golden`"
    );
}

#[test]
fn parameter_start_values_are_the_vehicle_defaults() {
    let iface = <fmu_plant::PlantModel as fmi2::CoSimModel>::interface();
    let values = fmi2::Values::from_start(&iface.info);
    let p = fmu_plant::model::params_from(&values).expect("defaults valid");
    assert_eq!(p, vehicle::PlantParams::default());
}
