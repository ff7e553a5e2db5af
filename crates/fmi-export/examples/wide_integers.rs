//! FMI 3.0's 64-bit integers carried exactly, exported as an FMU (`WideIntegers.fmu`, FMI 3.0 only). Its FMI 2.0
//! functions are stamped as any model's are, and `fmi2Instantiate` refuses with the reason: FMI 2.0 has no 64-bit
//! integer type (the build writes no FMI 2.0 description for it).
#![allow(non_snake_case)]

fmi_export::export_fmu!(fmi_export::example::WideIntegers);
fmi_export::export_fmu3!(fmi_export::example::WideIntegers);
