//! The calls of an FMI 3.0 instance behind [`Slave`]'s methods. The master addresses scalars (an array's
//! elements one by one, [`crate::description::fmi3`]); FMI 3.0 reads and writes whole variables, so a run of
//! scalars that is a whole array, in order, is one call, and a single element is read (or read, changed and
//! written back) through the whole array.

use std::ffi::{c_char, c_uint, c_void, CStr, CString};

use fmi3_sys as s3;
use s3::Fmi3Functions;

use super::{c_text, EventInfo, Interface, LogSink, Slave, StepOutcome, Value};
use crate::description::{Fmi3Scalar, Fmi3Type, ScalarVariable, VarType};
use crate::error::{fail, Result};

/// The FMI 3.0 logger: `environment` is the instance's [`LogSink`].
unsafe extern "C" fn log_message(
    environment: *mut c_void,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings.
    let text = |p| unsafe { c_text(p) };
    let _ = std::panic::catch_unwind(|| {
        if environment.is_null() {
            return;
        }
        // SAFETY: the environment is the Box<LogSink> owned by the Slave that instantiated this FMU.
        let sink = unsafe { &*(environment as *const LogSink) };
        sink.push(&sink.instance, status, &text(category), &text(message));
    });
}

/// fmi3InstantiateCoSimulation (no event mode, no early return, no intermediate update) or
/// fmi3InstantiateModelExchange.
///
/// # Safety
/// The strings are NUL-terminated; `log` outlives the instance.
pub unsafe fn instantiate(
    f: &Fmi3Functions,
    interface: Interface,
    name: &CStr,
    token: &CStr,
    resources: &CStr,
    logging_on: bool,
    log: &LogSink,
) -> *mut c_void {
    let environment = log as *const LogSink as *mut c_void;
    // SAFETY: the functions were checked present when the FMU was opened; the arguments are valid.
    unsafe {
        match interface {
            Interface::CoSimulation => (f.fmi3InstantiateCoSimulation.expect("checked when opened"))(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                environment,
                Some(log_message),
                None,
            ),
            Interface::ModelExchange => (f.fmi3InstantiateModelExchange.expect("checked when opened"))(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                logging_on,
                environment,
                Some(log_message),
            ),
        }
    }
}

/// Calls `$f(slave, (get name, set name), (getter, setter), args…)` with the functions of integer type `$ty`
/// (an Enumeration is an Int64), once for every type, for reads and writes alike.
macro_rules! by_integer_type {
    ($slave:expr, $ty:expr, $f:ident($($arg:expr),*)) => {{
        let s = $slave;
        let f = s.f3();
        match $ty {
            Fmi3Type::Int8 => $f(s, ("fmi3GetInt8", "fmi3SetInt8"), (f.fmi3GetInt8, f.fmi3SetInt8), $($arg),*),
            Fmi3Type::UInt8 => $f(s, ("fmi3GetUInt8", "fmi3SetUInt8"), (f.fmi3GetUInt8, f.fmi3SetUInt8), $($arg),*),
            Fmi3Type::Int16 => $f(s, ("fmi3GetInt16", "fmi3SetInt16"), (f.fmi3GetInt16, f.fmi3SetInt16), $($arg),*),
            Fmi3Type::UInt16 => $f(s, ("fmi3GetUInt16", "fmi3SetUInt16"), (f.fmi3GetUInt16, f.fmi3SetUInt16), $($arg),*),
            Fmi3Type::Int32 => $f(s, ("fmi3GetInt32", "fmi3SetInt32"), (f.fmi3GetInt32, f.fmi3SetInt32), $($arg),*),
            Fmi3Type::UInt32 => $f(s, ("fmi3GetUInt32", "fmi3SetUInt32"), (f.fmi3GetUInt32, f.fmi3SetUInt32), $($arg),*),
            Fmi3Type::UInt64 => $f(s, ("fmi3GetUInt64", "fmi3SetUInt64"), (f.fmi3GetUInt64, f.fmi3SetUInt64), $($arg),*),
            _ => $f(s, ("fmi3GetInt64", "fmi3SetInt64"), (f.fmi3GetInt64, f.fmi3SetInt64), $($arg),*),
        }
    }};
}

/// Runs `f` on `len` values of room: on the stack for the small variables a step loop reads and writes (so it
/// allocates nothing), on the heap for a large array.
fn with_buffer<T: Copy + Default, R>(len: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    const SMALL: usize = 16;
    if len <= SMALL {
        let mut room = [T::default(); SMALL];
        f(&mut room[..len])
    } else {
        f(&mut vec![T::default(); len])
    }
}

/// The getter and the setter of one numeric C type of FMI 3.0.
type Getter<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut T, usize) -> c_uint;
type Setter<T> = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const T, usize) -> c_uint;

impl Slave {
    fn f3(&self) -> &Fmi3Functions {
        self.fmi3().expect("an FMI 3.0 instance")
    }

    /// The FMI 3.0 facts of scalar `reference` (its position in the description).
    fn scalar(&self, reference: u32) -> Fmi3Scalar {
        self.fmu.description.variables[reference as usize].fmi3.expect("an FMI 3.0 description's scalar")
    }

    /// A function `pick` chooses, which the FMU must export.
    fn function<T>(&self, name: &str, pick: impl FnOnce(&Fmi3Functions) -> Option<T>) -> Result<T> {
        pick(self.f3()).ok_or_else(|| fail!("{} ({}): the FMU does not export {name}", self.name, self.fmu.shown))
    }

    /// A function of the instance alone (ExitInitializationMode, Terminate, EnterEventMode, …).
    pub(crate) fn call3(
        &self,
        name: &str,
        pick: impl FnOnce(&Fmi3Functions) -> Option<unsafe extern "C" fn(*mut c_void) -> c_uint>,
    ) -> Result<()> {
        let call = self.function(name, pick)?;
        // SAFETY: a live instance of this binary.
        self.check(name, unsafe { call(self.component) })
    }

    pub(crate) fn enter_initialization_mode3(&self) -> Result<()> {
        let super::Experiment { start, stop, tolerance } = self.experiment.get();
        let enter = self.function("fmi3EnterInitializationMode", |f| f.fmi3EnterInitializationMode)?;
        // SAFETY: a live instance.
        let st = unsafe {
            enter(
                self.component,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", st)
    }

    /// [`Slave::directional_derivative`] for FMI 3.0, whose knowns and unknowns are whole variables: each
    /// scalar's variable is passed once, its elements' seeds in place (zero for the elements not asked for), and
    /// each unknown scalar picked from its variable's sensitivities.
    pub(crate) fn directional_derivative3(
        &self,
        unknowns: &[&ScalarVariable],
        knowns: &[&ScalarVariable],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<()> {
        let call = self.function("fmi3GetDirectionalDerivative", |f| f.fmi3GetDirectionalDerivative)?;
        let known = Whole::of(knowns);
        let unknown = Whole::of(unknowns);
        if let Some(v) = unknowns.iter().chain(knowns).find(|v| v.fmi3.is_some_and(|e| e.ty != Fmi3Type::Float64)) {
            return Err(fail!("{}.{} is no Float64: directional derivatives are of Float64s", self.name, v.name));
        }
        let mut seeds = vec![0.0; known.len];
        for (k, &at) in known.at.iter().enumerate() {
            seeds[at] = seed[k];
        }
        let mut all = vec![0.0; unknown.len];
        // SAFETY: every array has the length passed.
        let st = unsafe {
            call(
                self.component,
                unknown.refs.as_ptr(),
                unknown.refs.len(),
                known.refs.as_ptr(),
                known.refs.len(),
                seeds.as_ptr(),
                seeds.len(),
                all.as_mut_ptr(),
                all.len(),
            )
        };
        self.check("fmi3GetDirectionalDerivative", st)?;
        for (k, &at) in unknown.at.iter().enumerate() {
            sensitivity[k] = all[at];
        }
        Ok(())
    }

    /// Reads all `out.len()` values of variable `vr` of numeric type `T`.
    fn read<T>(&self, name: &str, get: Option<Getter<T>>, vr: u32, out: &mut [T]) -> Result<()> {
        self.read_many(name, get, &[vr], out)
    }

    /// The values of the variables `vrs`, in order, into `out` (which holds exactly their values): one call.
    fn read_many<T>(&self, name: &str, get: Option<Getter<T>>, vrs: &[u32], out: &mut [T]) -> Result<()> {
        let get = get.ok_or_else(|| fail!("{} ({}): the FMU does not export {name}", self.name, self.fmu.shown))?;
        // SAFETY: `out` has room for the variables' values.
        let st = unsafe { get(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        self.check(name, st)
    }

    fn write<T>(&self, name: &str, set: Option<Setter<T>>, vr: u32, values: &[T]) -> Result<()> {
        self.write_many(name, set, &[vr], values)
    }

    /// Sets the variables `vrs` to `values` (exactly their values, in order): one call.
    fn write_many<T>(&self, name: &str, set: Option<Setter<T>>, vrs: &[u32], values: &[T]) -> Result<()> {
        let set = set.ok_or_else(|| fail!("{} ({}): the FMU does not export {name}", self.name, self.fmu.shown))?;
        // SAFETY: `values` holds the variables' values.
        let st = unsafe { set(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
        self.check(name, st)
    }

    /// All values of a Float variable, as f64.
    fn read_floats(&self, e: Fmi3Scalar, out: &mut [f64]) -> Result<()> {
        match e.ty {
            Fmi3Type::Float64 => self.read("fmi3GetFloat64", self.f3().fmi3GetFloat64, e.value_reference, out),
            _ => with_buffer(out.len(), |narrow: &mut [f32]| {
                self.read("fmi3GetFloat32", self.f3().fmi3GetFloat32, e.value_reference, narrow)?;
                out.iter_mut().zip(narrow.iter()).for_each(|(o, &x)| *o = x as f64);
                Ok(())
            }),
        }
    }

    fn write_floats(&self, e: Fmi3Scalar, values: &[f64]) -> Result<()> {
        match e.ty {
            Fmi3Type::Float64 => self.write("fmi3SetFloat64", self.f3().fmi3SetFloat64, e.value_reference, values),
            _ => with_buffer(values.len(), |narrow: &mut [f32]| {
                narrow.iter_mut().zip(values).for_each(|(n, &x)| *n = x as f32);
                self.write("fmi3SetFloat32", self.f3().fmi3SetFloat32, e.value_reference, narrow)
            }),
        }
    }

    /// How many of `refs`, from the first, are the whole array the first starts (in order): that many move in
    /// one call; 1 for a scalar variable; 0 for an element read or written on its own.
    fn whole(&self, refs: &[u32]) -> usize {
        let e = self.scalar(refs[0]);
        if e.len == 1 {
            return 1;
        }
        let in_order = e.element == 0
            && refs.len() >= e.len
            && refs[..e.len].iter().enumerate().all(|(k, &r)| r == refs[0] + k as u32);
        if in_order {
            e.len
        } else {
            0
        }
    }

    /// Walks `refs` in runs for `each(scalar, k, run)`: `Some(n)` when `refs[k..k + n]` are a whole array (or a
    /// scalar variable) in order, moved in one call; `None` for an element read or written on its own.
    fn in_runs(
        &self,
        refs: &[u32],
        mut each: impl FnMut(Fmi3Scalar, usize, Option<usize>) -> Result<()>,
    ) -> Result<()> {
        let mut k = 0;
        while k < refs.len() {
            let e = self.scalar(refs[k]);
            match self.whole(&refs[k..]) {
                0 => {
                    each(e, k, None)?;
                    k += 1;
                }
                n => {
                    each(e, k, Some(n))?;
                    k += n;
                }
            }
        }
        Ok(())
    }

    /// Walks `refs` as [`Slave::in_runs`] does, but hands consecutive whole Float64 variables over together, as
    /// `Float64s(their value references, their part of the values)`, so that they move in one call (as FMI 2.0
    /// moves any list of Reals in one fmi2GetReal).
    fn in_float64_batches(&self, refs: &[u32], mut each: impl FnMut(Batch) -> Result<()>) -> Result<()> {
        let mut vrs = self.batch.borrow_mut();
        vrs.clear();
        let mut start = 0;
        self.in_runs(refs, |e, k, run| match run {
            Some(n) if e.ty == Fmi3Type::Float64 => {
                if vrs.is_empty() {
                    start = k;
                }
                vrs.push(e.value_reference);
                if k + n == refs.len() {
                    each(Batch::Float64s(&vrs, start..k + n))?;
                    vrs.clear();
                }
                Ok(())
            }
            _ => {
                if !vrs.is_empty() {
                    each(Batch::Float64s(&vrs, start..k))?;
                    vrs.clear();
                }
                each(Batch::One(e, k, run))
            }
        })
    }

    /// The value references of the whole Float64 variables that `refs` is, in order, if it is such a list.
    pub(crate) fn whole_float64s(&self, refs: &[u32]) -> Option<Vec<u32>> {
        let (mut whole, mut batches) = (None, 0);
        let _ = self.in_float64_batches(refs, |batch| {
            batches += 1;
            if let Batch::Float64s(vrs, range) = batch {
                if range == (0..refs.len()) {
                    whole = Some(vrs.to_vec());
                }
            }
            Ok(())
        });
        whole.filter(|_| batches == 1)
    }

    /// Whole Float64 variables `vrs` in one fmi3GetFloat64.
    pub(crate) fn read_float64s(&self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.read_many("fmi3GetFloat64", self.f3().fmi3GetFloat64, vrs, out)
    }

    /// Whole Float64 variables `vrs` set in one fmi3SetFloat64.
    pub(crate) fn write_float64s(&self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.write_many("fmi3SetFloat64", self.f3().fmi3SetFloat64, vrs, values)
    }

    /// A single scalar Float64 variable (a value read or set by name): its own value reference is the call's.
    fn single_float64(&self, refs: &[u32]) -> Option<u32> {
        let [one] = refs else { return None };
        let e = self.scalar(*one);
        (e.ty == Fmi3Type::Float64 && e.len == 1).then_some(e.value_reference)
    }

    pub(crate) fn get_real3(&self, refs: &[u32], out: &mut [f64]) -> Result<()> {
        if let Some(vr) = self.single_float64(refs) {
            return self.read_float64s(&[vr], out);
        }
        self.in_float64_batches(refs, |batch| match batch {
            Batch::Float64s(vrs, range) => {
                self.read_many("fmi3GetFloat64", self.f3().fmi3GetFloat64, vrs, &mut out[range])
            }
            Batch::One(e, k, Some(n)) => self.read_floats(e, &mut out[k..k + n]),
            Batch::One(e, k, None) => {
                let mut all = self.scratch.borrow_mut();
                all.resize(e.len, 0.0);
                self.read_floats(e, &mut all)?;
                out[k] = all[e.element];
                Ok(())
            }
        })
    }

    pub(crate) fn set_real3(&self, refs: &[u32], values: &[f64]) -> Result<()> {
        if let Some(vr) = self.single_float64(refs) {
            return self.write_float64s(&[vr], values);
        }
        self.in_float64_batches(refs, |batch| match batch {
            Batch::Float64s(vrs, range) => {
                self.write_many("fmi3SetFloat64", self.f3().fmi3SetFloat64, vrs, &values[range])
            }
            Batch::One(e, k, Some(n)) => self.write_floats(e, &values[k..k + n]),
            Batch::One(e, k, None) => {
                // One element: the others keep their values.
                let mut all = self.scratch.borrow_mut();
                all.resize(e.len, 0.0);
                self.read_floats(e, &mut all)?;
                all[e.element] = values[k];
                self.write_floats(e, &all)
            }
        })
    }

    /// Element `e.element` of an integer variable, exactly, by its exact type.
    fn read_integer(&self, e: Fmi3Scalar) -> Result<i128> {
        fn widen<T: Copy + Default + Into<i128>>(
            slave: &Slave,
            (name, _): (&str, &str),
            (get, _): (Option<Getter<T>>, Option<Setter<T>>),
            e: Fmi3Scalar,
        ) -> Result<i128> {
            with_buffer(e.len, |all: &mut [T]| {
                slave.read(name, get, e.value_reference, all)?;
                Ok(all[e.element].into())
            })
        }
        by_integer_type!(self, e.ty, widen(e))
    }

    /// Sets element `e.element` of an integer variable (the others keep their values).
    fn write_integer(&self, e: Fmi3Scalar, name: &str, value: i128) -> Result<()> {
        fn narrow<T: Copy + Default + TryFrom<i128>>(
            slave: &Slave,
            functions: (&str, &str),
            (get, set): (Option<Getter<T>>, Option<Setter<T>>),
            e: Fmi3Scalar,
            name: &str,
            value: i128,
        ) -> Result<()> {
            let v = T::try_from(value).map_err(|_| fail!("{name} = {value} is outside the range of its type"))?;
            with_buffer(e.len, |all: &mut [T]| {
                if e.len > 1 {
                    slave.read(functions.0, get, e.value_reference, all)?;
                }
                all[e.element] = v;
                slave.write(functions.1, set, e.value_reference, all)
            })
        }
        by_integer_type!(self, e.ty, narrow(e, name, value))
    }

    fn read_boolean(&self, e: Fmi3Scalar) -> Result<bool> {
        with_buffer(e.len, |all: &mut [bool]| {
            self.read("fmi3GetBoolean", self.f3().fmi3GetBoolean, e.value_reference, all)?;
            Ok(all[e.element])
        })
    }

    fn write_boolean(&self, e: Fmi3Scalar, value: bool) -> Result<()> {
        with_buffer(e.len, |all: &mut [bool]| {
            if e.len > 1 {
                self.read("fmi3GetBoolean", self.f3().fmi3GetBoolean, e.value_reference, all)?;
            }
            all[e.element] = value;
            self.write("fmi3SetBoolean", self.f3().fmi3SetBoolean, e.value_reference, all)
        })
    }

    fn read_strings(&self, e: Fmi3Scalar) -> Result<Vec<String>> {
        let mut all: Vec<s3::fmi3String> = vec![std::ptr::null(); e.len];
        self.read("fmi3GetString", self.f3().fmi3GetString, e.value_reference, &mut all)?;
        // SAFETY: the FMU's strings are valid until its next call.
        Ok(all
            .into_iter()
            .map(
                |p| {
                    if p.is_null() {
                        String::new()
                    } else {
                        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
                    }
                },
            )
            .collect())
    }

    /// Every element of a Binary variable (fmi3GetBinary gives each element's size and bytes).
    fn read_binaries(&self, e: Fmi3Scalar) -> Result<Vec<Vec<u8>>> {
        let get = self.function("fmi3GetBinary", |f| f.fmi3GetBinary)?;
        let mut sizes = vec![0usize; e.len];
        let mut pointers: Vec<s3::fmi3Binary> = vec![std::ptr::null(); e.len];
        // SAFETY: a live instance; the buffers hold the variable's elements.
        let status =
            unsafe { get(self.component, &e.value_reference, 1, sizes.as_mut_ptr(), pointers.as_mut_ptr(), e.len) };
        self.check("fmi3GetBinary", status)?;
        // SAFETY: the FMU's bytes are valid until its next call.
        Ok(sizes
            .iter()
            .zip(&pointers)
            .map(
                |(&n, &p)| {
                    if p.is_null() || n == 0 {
                        vec![]
                    } else {
                        unsafe { std::slice::from_raw_parts(p, n) }.to_vec()
                    }
                },
            )
            .collect())
    }

    /// Sets element `e.element` of a Binary variable to `bytes` (the others keep their values).
    fn write_binary(&self, e: Fmi3Scalar, bytes: &[u8]) -> Result<()> {
        let set = self.function("fmi3SetBinary", |f| f.fmi3SetBinary)?;
        let mut all = if e.len > 1 { self.read_binaries(e)? } else { vec![vec![]] };
        all[e.element] = bytes.to_vec();
        let sizes: Vec<usize> = all.iter().map(Vec::len).collect();
        let pointers: Vec<s3::fmi3Binary> = all.iter().map(|b| b.as_ptr()).collect();
        // SAFETY: a live instance; the buffers hold the variable's elements and outlive the call.
        let status = unsafe { set(self.component, &e.value_reference, 1, sizes.as_ptr(), pointers.as_ptr(), e.len) };
        self.check("fmi3SetBinary", status)
    }

    fn unsupported(&self, var: &ScalarVariable, e: Fmi3Scalar) -> crate::error::Error {
        fail!("{}.{} is an FMI 3.0 {}, which this import does not read or write", self.name, var.name, e.ty.name())
    }

    pub(crate) fn get3(&self, var: &ScalarVariable) -> Result<Value> {
        let e = var.fmi3.expect("an FMI 3.0 description's scalar");
        Ok(match e.ty {
            Fmi3Type::Clock => return Err(self.unsupported(var, e)),
            Fmi3Type::Binary => Value::Binary(self.read_binaries(e)?.swap_remove(e.element)),
            _ => match var.var_type {
                VarType::Real => {
                    let mut v = [0.0];
                    self.get_real3(&[var.value_reference], &mut v)?;
                    Value::Real(v[0])
                }
                VarType::Integer => Value::Integer(self.read_integer(e)?),
                VarType::Boolean => Value::Boolean(self.read_boolean(e)?),
                VarType::String => Value::String(self.read_strings(e)?.swap_remove(e.element)),
            },
        })
    }

    pub(crate) fn set3(&self, var: &ScalarVariable, value: &Value) -> Result<()> {
        let e = var.fmi3.expect("an FMI 3.0 description's scalar");
        let read_all = e.len > 1;
        match (e.ty, value) {
            (Fmi3Type::Clock, _) => Err(self.unsupported(var, e)),
            (_, Value::Binary(bytes)) => self.write_binary(e, bytes),
            (_, Value::Real(x)) => self.set_real3(&[var.value_reference], &[*x]),
            (_, Value::Integer(i)) => self.write_integer(e, &var.name, *i),
            (_, Value::Boolean(b)) => self.write_boolean(e, *b),
            (_, Value::String(text)) => {
                let mut all = if read_all { self.read_strings(e)? } else { vec![String::new()] };
                all[e.element] = text.clone();
                let owned = all
                    .iter()
                    .map(|t| CString::new(t.as_str()).map_err(|_| fail!("{}: string contains a NUL byte", var.name)))
                    .collect::<Result<Vec<CString>>>()?;
                let pointers: Vec<s3::fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
                self.write("fmi3SetString", self.f3().fmi3SetString, e.value_reference, &pointers)
            }
        }
    }

    pub(crate) fn do_step3(&self, t: f64, h: f64) -> Result<StepOutcome> {
        let step = self.function("fmi3DoStep", |f| f.fmi3DoStep)?;
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        // SAFETY: a live instance; the four outputs are valid.
        let st = unsafe { step(self.component, t, h, true, &mut event, &mut terminate, &mut early, &mut last) };
        if st <= s3::fmi3Warning && terminate {
            // A completed step ends at t + h; one that returned early says where it stopped.
            let at = if early || last > t { last } else { t + h };
            return Ok(StepOutcome::Terminated { at });
        }
        if st == s3::fmi3Discard {
            return Ok(if terminate {
                StepOutcome::Terminated { at: last }
            } else {
                StepOutcome::Discarded { last_successful_time: last }
            });
        }
        if st <= s3::fmi3Warning {
            return Ok(StepOutcome::Completed);
        }
        self.check(&format!("fmi3DoStep at t = {t}"), st).map(|_| StepOutcome::Completed)
    }

    pub(crate) fn update_discrete_states3(&self) -> Result<EventInfo> {
        let update = self.function("fmi3UpdateDiscreteStates", |f| f.fmi3UpdateDiscreteStates)?;
        let (mut needed, mut terminate, mut nominals, mut values, mut defined, mut next) =
            (false, false, false, false, false, 0.0);
        // SAFETY: a live instance; every output is valid.
        let st = unsafe {
            update(self.component, &mut needed, &mut terminate, &mut nominals, &mut values, &mut defined, &mut next)
        };
        self.check("fmi3UpdateDiscreteStates", st)?;
        Ok(EventInfo {
            new_discrete_states_needed: needed,
            terminate,
            states_changed: values,
            next_event_time: defined.then_some(next),
        })
    }

    pub(crate) fn completed_integrator_step3(&self) -> Result<(bool, bool)> {
        let completed = self.function("fmi3CompletedIntegratorStep", |f| f.fmi3CompletedIntegratorStep)?;
        let (mut event, mut terminate) = (false, false);
        // SAFETY: a live instance; both outputs are valid.
        let st = unsafe { completed(self.component, true, &mut event, &mut terminate) };
        self.check("fmi3CompletedIntegratorStep", st)?;
        Ok((event, terminate))
    }

    pub(crate) fn set_time3(&self, t: f64) -> Result<()> {
        let set = self.function("fmi3SetTime", |f| f.fmi3SetTime)?;
        // SAFETY: a live instance.
        self.check("fmi3SetTime", unsafe { set(self.component, t) })
    }

    pub(crate) fn set_continuous_states3(&self, x: &[f64]) -> Result<()> {
        let set = self.function("fmi3SetContinuousStates", |f| f.fmi3SetContinuousStates)?;
        // SAFETY: a live instance; `x` holds its length.
        self.check("fmi3SetContinuousStates", unsafe { set(self.component, x.as_ptr(), x.len()) })
    }

    /// One of the four model-exchange getters of arrays (the same C signature as FMI 2.0's).
    pub(crate) fn get_array3(
        &self,
        name: &str,
        pick: impl FnOnce(&Fmi3Functions) -> Option<fmi2_sys::fmi2GetDerivativesTYPE>,
        out: &mut [f64],
    ) -> Result<()> {
        let get = self.function(name, pick)?;
        self.get_array(name, get, out)
    }
}

/// A piece of a reference list, as [`Slave::in_float64_batches`] walks it.
enum Batch<'a> {
    /// Whole Float64 variables in a row: their value references and the range of values they hold.
    Float64s(&'a [u32], std::ops::Range<usize>),
    /// One variable (`Some(its values)`, from index k) or one element of an array (`None`).
    One(Fmi3Scalar, usize, Option<usize>),
}

/// The whole FMI 3.0 variables a list of scalars belongs to, each once, in the order of first appearance: their
/// value references, how many values they hold together, and where each scalar is among those values.
struct Whole {
    refs: Vec<u32>,
    len: usize,
    at: Vec<usize>,
}

impl Whole {
    fn of(scalars: &[&ScalarVariable]) -> Whole {
        let mut whole = Whole { refs: vec![], len: 0, at: vec![] };
        let mut offsets: Vec<usize> = vec![];
        for v in scalars {
            let e = v.fmi3.expect("an FMI 3.0 description's scalar");
            let k = match whole.refs.iter().position(|&r| r == e.value_reference) {
                Some(k) => k,
                None => {
                    whole.refs.push(e.value_reference);
                    offsets.push(whole.len);
                    whole.len += e.len;
                    whole.refs.len() - 1
                }
            };
            whole.at.push(offsets[k] + e.element);
        }
        whole
    }
}
