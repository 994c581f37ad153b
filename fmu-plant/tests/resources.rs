//! VehiclePlant needs no resources: instantiated with the location an importer passes for an
//! extracted FMU without a `resources/` folder, it logs no warning (only, with logging on, the
//! layer's info that the directory does not exist).

use fmi2::testing::{Fmu, Level, has};
use fmu_plant::PlantModel;

#[test]
fn an_absent_resources_folder_is_not_a_warning() {
    let extracted = std::env::temp_dir().join(format!("pathfmu-plant-{}", std::process::id()));
    let uri = format!("file://{}/resources", extracted.display());
    let p = Fmu::<PlantModel>::with("plant", true, Some(&uri));
    let logs = p.logs();
    assert!(!logs.iter().any(|r| r.level <= Level::Warn), "{logs:?}");
    assert!(
        has(
            &logs,
            Level::Info,
            &["resource directory", "does not exist"]
        ),
        "{logs:?}"
    );
}
