//! Prints this crate's declaration rendered as C (what the header test compiles beside the standard's headers).
fn main() {
    print!("{}", fmi2_sys::c_declaration());
}
