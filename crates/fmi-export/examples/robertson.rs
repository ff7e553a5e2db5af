//! The example stiff model, exported as an FMU: `cargo build --release -p fmi-export --example robertson`
//! builds `librobertson.so`, packaged as `Robertson.fmu` like the others.
#![allow(non_snake_case)]

fmi_export::export_fmu!(fmi_export::example::Robertson);
fmi_export::export_fmu3!(fmi_export::example::Robertson);
