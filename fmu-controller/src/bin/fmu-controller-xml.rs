//! Prints PathController's `modelDescription.xml` (generated from the same declaration as the binary).
fn main() {
    print!("{}", fmu_controller::model_description_xml());
}
