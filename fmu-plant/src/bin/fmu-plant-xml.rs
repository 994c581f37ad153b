//! Prints VehiclePlant's `modelDescription.xml` (generated from the same declaration as the binary).
fn main() {
    print!("{}", fmu_plant::model_description_xml());
}
