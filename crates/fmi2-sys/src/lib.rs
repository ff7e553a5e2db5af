//! The FMI 2.0 C interface, declared in Rust from the standard (FMI 2.0.x, `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`): the platform types, the enumerations, the callback struct, and the function types
//! of the 34 functions a co-simulation FMU exports and of the 10 a model-exchange FMU adds.
//!
//! What it is: plain declarations, so that an FMU written in Rust can check each exported function against
//! the standard's type at compile time, and a master can hold the functions it loads from an FMU's shared
//! library in [`Fmi2Functions`] (and [`Fmi2CsFunctions`], [`Fmi2MeFunctions`]). It needs no bindgen, no libclang and no copy of the standard's headers.
//!
//! Beside the C declaration, [`scalar`] has the four scalar types, the causalities and the variabilities as Rust
//! enums, which an FMU's and a master's code both use.
//!
//! What it is not: no loading of shared libraries (give [`Fmi2Functions::load`] a resolver, for example one
//! built on `libloading`), no safe wrappers.
//!
//! Keeping it honest: every declaration below is written once, inside a macro that also records it as text.
//! [`c_declaration`] renders that record as C (every name prefixed `ours_`), and the project's tests compile it
//! beside the standard's headers as fmpy installs them, asking the C compiler whether each type, function type,
//! struct field and constant is the same as the standard's.
//!
//! C enumerations are declared as `c_uint`: GCC and Clang give an enum with no negative enumerator the type
//! `unsigned int`, and the header test checks exactly that with the compiler.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

pub mod c_render;
pub mod scalar;

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};

/// One function type of the declaration, as text: for rendering and comparing, not for calling.
#[derive(Debug, Clone, Copy)]
pub struct FunctionType {
    /// The name of the function (`fmi2GetReal`) or, for a callback, of its pointer type.
    pub name: &'static str,
    /// The standard's name of the type (`fmi2GetRealTYPE`).
    pub type_name: &'static str,
    /// (parameter name, Rust type) in order.
    pub params: &'static [(&'static str, &'static str)],
    /// The Rust return type; empty for `void`.
    pub ret: &'static str,
    pub variadic: bool,
}

/// Declares platform types (`pub type`) and records them as text in `BASE_TYPES`, for the C rendering; shared with
/// fmi3-sys.
#[doc(hidden)]
#[macro_export]
macro_rules! base_types {
    ($( $(#[$m:meta])* $name:ident = $t:ty; )*) => {
        $( $(#[$m])* pub type $name = $t; )*
        /// The platform types (and enumerations) as (name, Rust type), in the standard's order.
        pub const BASE_TYPES: &[(&str, &str)] = &[$((stringify!($name), stringify!($t))),*];
    };
}

base_types! {
    /// Pointer to an FMU instance.
    fmi2Component = *mut c_void;
    /// Pointer to the master's environment, passed back to the callbacks unchanged.
    fmi2ComponentEnvironment = *mut c_void;
    /// Pointer to a saved FMU state.
    fmi2FMUstate = *mut c_void;
    fmi2ValueReference = c_uint;
    fmi2Real = f64;
    fmi2Integer = c_int;
    fmi2Boolean = c_int;
    fmi2Char = c_char;
    fmi2String = *const fmi2Char;
    fmi2Byte = c_char;
    /// `typedef enum { fmi2OK, ... } fmi2Status`.
    fmi2Status = c_uint;
    /// `typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type`.
    fmi2Type = c_uint;
    /// `typedef enum { fmi2DoStepStatus, ... } fmi2StatusKind`.
    fmi2StatusKind = c_uint;
}

/// Declares constants (`pub const`) and records them in `CONSTANTS`, for the C rendering; shared with fmi3-sys.
#[doc(hidden)]
#[macro_export]
macro_rules! constants {
    ($( $ty:ident { $($name:ident = $v:expr),* } )*) => {
        $( $( pub const $name: $ty = $v; )* )*
        /// The `#define`d and enumerated constants as (name, value).
        pub const CONSTANTS: &[(&str, i64)] = &[$( $((stringify!($name), $v as i64)),* ),*];
    };
}

constants! {
    fmi2Boolean { fmi2True = 1, fmi2False = 0 }
    fmi2Status { fmi2OK = 0, fmi2Warning = 1, fmi2Discard = 2, fmi2Error = 3, fmi2Fatal = 4, fmi2Pending = 5 }
    fmi2Type { fmi2ModelExchange = 0, fmi2CoSimulation = 1 }
    fmi2StatusKind { fmi2DoStepStatus = 0, fmi2PendingStatus = 1, fmi2LastSuccessfulTime = 2, fmi2Terminated = 3 }
}

macro_rules! callback_types {
    (@variadic) => { false };
    (@variadic $dots:tt) => { true };
    ($( $(#[$m:meta])* $name:ident ( $($p:ident : $pt:ty),* $(; $variadic:tt)? ) $(-> $ret:ty)? ; )*) => {
        $( $(#[$m])* pub type $name = Option<unsafe extern "C" fn($($p: $pt),* $(, $variadic)?) $(-> $ret)?>; )*
        /// The callback pointer types, in the standard's order.
        pub const CALLBACK_TYPES: &[FunctionType] = &[$(FunctionType {
            name: stringify!($name),
            type_name: stringify!($name),
            params: &[$((stringify!($p), stringify!($pt))),*],
            ret: concat!($(stringify!($ret))?),
            variadic: callback_types!(@variadic $($variadic)?),
        }),*];
    };
}

callback_types! {
    /// printf-style: `message` is a format string for the arguments that follow (`; ...` marks the variadic tail).
    fmi2CallbackLogger(componentEnvironment: fmi2ComponentEnvironment, instanceName: fmi2String, status: fmi2Status, category: fmi2String, message: fmi2String; ...);
    fmi2CallbackAllocateMemory(nobj: usize, size: usize) -> *mut c_void;
    fmi2CallbackFreeMemory(obj: *mut c_void);
    fmi2StepFinished(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status);
}

macro_rules! c_struct {
    ($(#[$m:meta])* $name:ident, $fields:ident { $($field:ident : $ft:ty),* $(,)? }) => {
        $(#[$m])*
        #[repr(C)]
        #[derive(Debug, Clone, Copy)]
        pub struct $name { $(pub $field: $ft),* }
        #[doc = concat!("The fields of [`", stringify!($name), "`] as (name, Rust type), in order.")]
        pub const $fields: &[(&str, &str)] = &[$((stringify!($field), stringify!($ft))),*];
    };
}

c_struct! {
    /// What the master hands to `fmi2Instantiate`; valid only during that call (an FMU copies it).
    fmi2CallbackFunctions, CALLBACK_FIELDS {
        logger: fmi2CallbackLogger,
        allocateMemory: fmi2CallbackAllocateMemory,
        freeMemory: fmi2CallbackFreeMemory,
        stepFinished: fmi2StepFinished,
        componentEnvironment: fmi2ComponentEnvironment,
    }
}

c_struct! {
    /// What `fmi2NewDiscreteStates` reports after one event iteration (model exchange).
    fmi2EventInfo, EVENT_INFO_FIELDS {
        newDiscreteStatesNeeded: fmi2Boolean,
        terminateSimulation: fmi2Boolean,
        nominalsOfContinuousStatesChanged: fmi2Boolean,
        valuesOfContinuousStatesChanged: fmi2Boolean,
        nextEventTimeDefined: fmi2Boolean,
        nextEventTime: fmi2Real,
    }
}

/// What a stand-in for a function an FMU does not export returns: fmi2Error for a status, NULL for a pointer.
pub trait Absent {
    fn absent() -> Self;
}

impl Absent for c_uint {
    /// fmi2Error (every function type returning a `c_uint` returns an fmi2Status).
    fn absent() -> Self {
        fmi2Error
    }
}

impl<T> Absent for *const T {
    fn absent() -> Self {
        std::ptr::null()
    }
}

impl<T> Absent for *mut T {
    fn absent() -> Self {
        std::ptr::null_mut()
    }
}

macro_rules! function_types {
    ($(#[$tm:meta])* $table:ident, $types:ident, $count:literal, $stubs:ident;
     $( $(#[$m:meta])* $name:ident : $ty:ident ( $($p:ident : $pt:ty),* ) $(-> $ret:ty)? ; )*) => {
        $( $(#[$m])* pub type $ty = unsafe extern "C" fn($($p: $pt),*) $(-> $ret)?; )*

        /// Stand-ins of the functions of one table, for a binary that does not export some: each returns
        /// fmi2Error (or NULL) and touches nothing.
        mod $stubs {
            #![allow(unused_variables)]
            use super::*;
            $( pub unsafe extern "C" fn $name($($p: $pt),*) $(-> $ret)? { $( return <$ret as Absent>::absent(); )? } )*
        }

        #[doc = concat!("The function types of [`", stringify!($table), "`], in the standard's order.")]
        pub const $types: [FunctionType; $count] = [$(FunctionType {
            name: stringify!($name),
            type_name: stringify!($ty),
            params: &[$((stringify!($p), stringify!($pt))),*],
            ret: concat!($(stringify!($ret))?),
            variadic: false,
        }),*];

        $(#[$tm])*
        #[derive(Debug, Clone, Copy)]
        pub struct $table { $(pub $name: $ty),* }

        impl $table {
            /// Resolves all the functions with `resolve` (a symbol lookup by name: NULL or `None` when absent).
            /// On failure, returns the name of the first function missing.
            ///
            /// # Safety
            /// Each non-NULL address `resolve` returns must be a function with the standard's signature for
            /// that name, and stay valid as long as the returned table is used.
            pub unsafe fn load(resolve: impl FnMut(&CStr) -> Option<*const c_void>) -> Result<Self, &'static str> {
                // SAFETY: the caller's promise, passed on.
                unsafe { Self::load_allowing(resolve, |_| false) }.map(|(table, _)| table)
            }

            /// [`Self::load`], where a function `may_be_absent` names may be missing: a stand-in that returns
            /// fmi2Error takes its place, and its name is in the list returned beside the table.
            ///
            /// # Safety
            /// As for [`Self::load`].
            pub unsafe fn load_allowing(
                mut resolve: impl FnMut(&CStr) -> Option<*const c_void>,
                may_be_absent: impl Fn(&str) -> bool,
            ) -> Result<(Self, Vec<&'static str>), &'static str> {
                let mut absent = vec![];
                let table = $table { $($name: {
                    let name = CStr::from_bytes_with_nul(concat!(stringify!($name), "\0").as_bytes()).expect("a literal without NUL");
                    match resolve(name) {
                        Some(p) if !p.is_null() => {
                            // SAFETY: a non-NULL function address with this type (the caller's promise).
                            unsafe { std::mem::transmute::<*const c_void, $ty>(p) }
                        }
                        _ if may_be_absent(stringify!($name)) => {
                            absent.push(stringify!($name));
                            $stubs::$name
                        }
                        _ => return Err(stringify!($name)),
                    }
                }),*};
                Ok((table, absent))
            }
        }
    };
}

function_types! {
    /// The 25 functions every FMU's shared library exports, whichever interface it serves, resolved by name.
    Fmi2Functions, FUNCTION_TYPES, 25, absent_common;
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE() -> *const c_char;
    fmi2GetVersion: fmi2GetVersionTYPE() -> *const c_char;
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status;
    fmi2Instantiate: fmi2InstantiateTYPE(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String, fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component;
    fmi2FreeInstance: fmi2FreeInstanceTYPE(c: fmi2Component);
    fmi2SetupExperiment: fmi2SetupExperimentTYPE(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status;
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
    fmi2Terminate: fmi2TerminateTYPE(c: fmi2Component) -> fmi2Status;
    fmi2Reset: fmi2ResetTYPE(c: fmi2Component) -> fmi2Status;
    fmi2GetReal: fmi2GetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
    fmi2GetInteger: fmi2GetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
    fmi2GetBoolean: fmi2GetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
    fmi2GetString: fmi2GetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
    fmi2SetReal: fmi2SetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
    fmi2SetInteger: fmi2SetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
    fmi2SetBoolean: fmi2SetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
    fmi2SetString: fmi2SetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
    fmi2GetFMUstate: fmi2GetFMUstateTYPE(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
    fmi2SetFMUstate: fmi2SetFMUstateTYPE(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status;
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status;
}

function_types! {
    /// The 9 functions a co-simulation FMU exports beside the common ones, resolved by name.
    Fmi2CsFunctions, CS_FUNCTION_TYPES, 9, absent_cs;
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
    fmi2DoStep: fmi2DoStepTYPE(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status;
    fmi2CancelStep: fmi2CancelStepTYPE(c: fmi2Component) -> fmi2Status;
    fmi2GetStatus: fmi2GetStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
    fmi2GetRealStatus: fmi2GetRealStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatus: fmi2GetStringStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
}

function_types! {
    /// The 10 functions a model-exchange FMU exports beside the common ones, resolved by name.
    Fmi2MeFunctions, ME_FUNCTION_TYPES, 10, absent_me;
    fmi2EnterEventMode: fmi2EnterEventModeTYPE(c: fmi2Component) -> fmi2Status;
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status;
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE(c: fmi2Component) -> fmi2Status;
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE(c: fmi2Component, noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean) -> fmi2Status;
    fmi2SetTime: fmi2SetTimeTYPE(c: fmi2Component, time: fmi2Real) -> fmi2Status;
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status;
    fmi2GetDerivatives: fmi2GetDerivativesTYPE(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status;
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status;
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status;
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status;
}

/// The names of the 34 functions a co-simulation FMU exports (the common ones, then those of co-simulation), in
/// the standard's order.
pub fn function_names() -> impl Iterator<Item = &'static str> {
    FUNCTION_TYPES.iter().chain(CS_FUNCTION_TYPES.iter()).map(|f| f.name)
}

/// All 44 function types: the 25 common ones, the 9 of co-simulation, then the 10 of model exchange.
pub fn all_function_types() -> impl Iterator<Item = &'static FunctionType> {
    FUNCTION_TYPES.iter().chain(CS_FUNCTION_TYPES.iter()).chain(ME_FUNCTION_TYPES.iter())
}

/// The C spelling of a Rust type of this declaration ([`c_render::c_type`] for FMI 2.0).
///
/// # Panics
/// On a type this declaration does not use.
pub fn c_type(rust: &str) -> String {
    c_render::c_type(rust, "fmi2")
}

/// This declaration as C: `ours_`-prefixed typedefs of the platform types, callback pointer types, the callback
/// structs (replaced by the standard's where `OURS_USE_STANDARD_CALLBACK_STRUCT` is defined) and the 44 function types (function types, not pointers, as in `fmi2FunctionTypes.h`), plus X-macro
/// lists (`OURS_BASE_TYPES`, `OURS_CONSTANTS`, `OURS_CALLBACK_TYPES`, `OURS_CALLBACK_FIELDS`, `OURS_EVENT_INFO_FIELDS`,
/// `OURS_FUNCTIONS`)
/// that a test uses to compare each item with the standard's headers.
pub fn c_declaration() -> String {
    let mut c = String::from(
        "/* The fmi2-sys declaration rendered as C, every name prefixed ours_. */\n#include <stddef.h>\n\n",
    );
    c += &c_render::base_and_callback_types(BASE_TYPES, CALLBACK_TYPES, "fmi2");
    // Two distinct struct types are never compatible in C, so a checker that has compared the struct field by
    // field compares the function types that take it with the standard's struct in its place.
    c += "\n#ifdef OURS_USE_STANDARD_CALLBACK_STRUCT\ntypedef fmi2CallbackFunctions ours_fmi2CallbackFunctions;\ntypedef fmi2EventInfo ours_fmi2EventInfo;\n#else\ntypedef struct {\n";
    for (name, ty) in CALLBACK_FIELDS {
        // The field types are the `Option<fn>` callback aliases or a platform type: both render by name.
        c += &format!("    {} {name};\n", c_type(ty));
    }
    c += "} ours_fmi2CallbackFunctions;\ntypedef struct {\n";
    for (name, ty) in EVENT_INFO_FIELDS {
        c += &format!("    {} {name};\n", c_type(ty));
    }
    c += "} ours_fmi2EventInfo;\n#endif\n\n";
    for f in all_function_types() {
        c += &c_render::function_type(f, "fmi2");
    }
    use c_render::x_list;
    c += "\n";
    c += &x_list("OURS_BASE_TYPES", BASE_TYPES.iter().map(|(n, _)| format!("X({n})")));
    c += &x_list("OURS_CONSTANTS", CONSTANTS.iter().map(|(n, v)| format!("X({n}, {v})")));
    c += &x_list("OURS_CALLBACK_TYPES", CALLBACK_TYPES.iter().map(|f| format!("X({})", f.name)));
    c += &x_list("OURS_CALLBACK_FIELDS", CALLBACK_FIELDS.iter().map(|(n, _)| format!("X({n})")));
    c += &x_list("OURS_EVENT_INFO_FIELDS", EVENT_INFO_FIELDS.iter().map(|(n, _)| format!("X({n})")));
    c += &x_list("OURS_FUNCTIONS", all_function_types().map(|f| format!("X({})", f.name)));
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_type_names_agree() {
        for f in all_function_types() {
            assert_eq!(f.type_name, format!("{}TYPE", f.name));
        }
        let names: std::collections::BTreeSet<_> = function_names().collect();
        assert_eq!(names.len(), 34);
        let all: std::collections::BTreeSet<_> = all_function_types().map(|f| f.name).collect();
        assert_eq!(all.len(), 44);
    }

    #[test]
    fn rust_types_render_as_c() {
        assert_eq!(c_type("* const fmi2ValueReference"), "const ours_fmi2ValueReference*");
        assert_eq!(c_type("*mut c_void"), "void*");
        assert_eq!(c_type("usize"), "size_t");
        let c = c_declaration();
        assert!(c.contains("typedef ours_fmi2Status ours_fmi2GetRealTYPE(ours_fmi2Component c, const ours_fmi2ValueReference* vr, size_t nvr, ours_fmi2Real* value);"), "{c}");
        assert!(c.contains("typedef const char* ours_fmi2GetVersionTYPE(void);"), "{c}");
        assert!(c.contains("ours_fmi2String message, ...);"), "{c}");
    }

    #[test]
    #[should_panic(expected = "fmi2-sys: no C rendering for the Rust type `String`")]
    fn an_unknown_type_is_refused_rather_than_rendered() {
        c_type("String");
    }

    #[test]
    fn load_reports_the_first_missing_function() {
        let err = unsafe { Fmi2Functions::load(|_| None) }.unwrap_err();
        assert_eq!(err, "fmi2GetTypesPlatform");
        extern "C" fn dummy() {}
        let err = unsafe {
            Fmi2CsFunctions::load(|name| (name.to_bytes() != b"fmi2DoStep").then_some(dummy as *const c_void))
        }
        .unwrap_err();
        assert_eq!(err, "fmi2DoStep");
    }

    #[test]
    fn a_function_allowed_to_be_absent_is_a_stand_in_that_returns_error_and_is_listed() {
        extern "C" fn dummy() {}
        let present = |name: &CStr| (name.to_bytes() != b"fmi2CancelStep").then_some(dummy as *const c_void);
        let (table, absent) = unsafe { Fmi2CsFunctions::load_allowing(present, |n| n == "fmi2CancelStep") }.unwrap();
        assert_eq!(absent, ["fmi2CancelStep"]);
        assert_eq!(unsafe { (table.fmi2CancelStep)(std::ptr::null_mut()) }, fmi2Error);
        let refused = unsafe { Fmi2CsFunctions::load_allowing(present, |n| n == "fmi2DoStep") }.unwrap_err();
        assert_eq!(refused, "fmi2CancelStep", "only the names allowed may be absent");
    }
}
