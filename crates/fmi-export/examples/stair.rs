//! The example model without continuous states that ends the simulation, exported as an FMU: `cargo build
//! --release -p fmi-export --example stair` builds `libstair.so`, packaged as `Stair.fmu` like the others.
#![allow(non_snake_case)]

fmi_export::export_fmu!(fmi_export::example::Stair);
fmi_export::export_fmu3!(fmi_export::example::Stair);
