//! Opening an FMU: a `.fmu` zip (unpacked into the cache, or a private temporary folder removed on drop) or an
//! extracted folder; reading and checking its modelDescription.xml; loading the binary of each interface it
//! declares and ships for this platform (co-simulation, model exchange: one library when they share a
//! modelIdentifier, two when not) with its functions resolved: for FMI 2.0 the 25 common ones and the 9 of
//! co-simulation and the 10 of model exchange as the binary serves them, for FMI 3.0 those the master calls.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use fmi2_sys::{Fmi2CsFunctions, Fmi2Functions, Fmi2MeFunctions};
use fmi3_sys::Fmi3Functions;

use crate::description::{parse, ModelDescription};
use crate::error::{fail, Context, IoContext, Result};

/// The platform folder of binaries on this machine, as FMI 2.0 names it.
pub const PLATFORM: &str = "linux64";
/// The same folder as FMI 3.0 names it.
pub const PLATFORM3: &str = "x86_64-linux";

/// The functions of an FMU's binary, by the standard it implements.
pub enum Api {
    /// An FMI 2.0 binary.
    Fmi2 {
        /// The 25 common functions, valid while the library is loaded.
        functions: Box<Fmi2Functions>,
        /// The 9 co-simulation functions, when this binary serves `<CoSimulation>`.
        cs: Option<Box<Fmi2CsFunctions>>,
        /// The 10 model-exchange functions, when this binary serves `<ModelExchange>`.
        me: Option<Box<Fmi2MeFunctions>>,
        /// The functions the binary does not export, which the tables hold stand-ins for that return
        /// fmi2Error (only those cablesim never calls or can do without: see `may_be_absent2`).
        absent: Vec<&'static str>,
    },
    /// Every function the binary exports (the master checked those it calls when it opened the FMU).
    Fmi3(Box<Fmi3Functions>),
}

/// One loaded binary of an FMU: `binaries/<platform>/<modelIdentifier>.so` and its functions.
pub struct Binary {
    /// Its modelIdentifier, the file's name without the extension.
    pub model_identifier: String,
    /// The binary's functions, valid while `_library` is loaded.
    pub api: Api,
    _library: libloading::Library,
}

/// The FMI 3.0 functions a co-simulation master calls, and those model exchange adds.
const FMI3_COMMON: [&str; 12] = [
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetString",
    "fmi3SetString",
];
const FMI3_CO_SIMULATION: [&str; 2] = ["fmi3InstantiateCoSimulation", "fmi3DoStep"];
const FMI3_MODEL_EXCHANGE: [&str; 11] = [
    "fmi3InstantiateModelExchange",
    "fmi3EnterEventMode",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
];

/// A folder under the system temp dir that is removed when dropped.
#[derive(Debug)]
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// A new empty folder whose name holds `label` (made safe).
    pub fn new(label: &str) -> Result<Self> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let safe: String = label.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
        let dir = std::env::temp_dir().join(format!(
            "cablesim-{}-{}-{safe}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).at(&dir)?;
        Ok(TempDir(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Where an archive was unpacked: the unpack cache (shared, kept), or a private temporary folder (removed on drop).
#[derive(Debug)]
pub enum Unpacked {
    /// In the unpack cache, locked while it is used.
    Cached(crate::cache::Entry),
    /// In a private folder, removed on drop.
    Temp(TempDir),
}

impl Unpacked {
    /// The folder the archive's files are in.
    pub fn path(&self) -> &Path {
        match self {
            Unpacked::Cached(entry) => &entry.path,
            Unpacked::Temp(dir) => &dir.0,
        }
    }
}

/// Unpacks the entries of the checked `archive` that `wanted` selects: into the unpack cache when there is one
/// and `private` is false, else into a new temporary folder named after `label`.
pub fn unpack(
    archive: &mut crate::archive::Checked,
    label: &str,
    private: bool,
    wanted: &dyn Fn(&str) -> bool,
) -> Result<Unpacked> {
    if let Some(cache) = crate::cache::current().filter(|_| !private) {
        if let Some(entry) = cache.unpack(archive, wanted)? {
            return Ok(Unpacked::Cached(entry));
        }
    }
    let dir = TempDir::new(label)?;
    archive.extract(&dir.0, wanted)?;
    Ok(Unpacked::Temp(dir))
}

/// Parses an FMU's modelDescription.xml text; errors name `shown`, the FMU as the user gave it. A run reads
/// each description more than once (the system's checks, then the open), and a sweep's workers each open the
/// same FMUs: the last few texts parsed are remembered with their description, since parsing costs far more
/// than comparing the text.
fn parse_named(xml: &str, shown: &Path) -> Result<ModelDescription> {
    const REMEMBERED: usize = 16;
    static PARSED: std::sync::Mutex<Vec<(String, ModelDescription)>> = std::sync::Mutex::new(Vec::new());
    let found =
        PARSED.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(text, _)| text == xml).map(|p| p.1.clone());
    if let Some(description) = found {
        return Ok(description);
    }
    let description = parse(xml).context(|| format!("{}: modelDescription.xml", shown.display()))?;
    let mut parsed = PARSED.lock().unwrap_or_else(|e| e.into_inner());
    if parsed.len() == REMEMBERED {
        parsed.remove(0);
    }
    parsed.push((xml.to_owned(), description.clone()));
    Ok(description)
}

/// The description in an extracted FMU folder `root`.
fn description_in(root: &Path, shown: &Path) -> Result<ModelDescription> {
    let bytes = std::fs::read(root.join("modelDescription.xml"))
        .map_err(|_| fail!("{}: no modelDescription.xml in the FMU", shown.display()))?;
    let xml =
        String::from_utf8(bytes).map_err(|e| fail!("{}: modelDescription.xml is not UTF-8 ({e})", shown.display()))?;
    parse_named(&xml, shown)
}

/// The description inside a checked `.fmu` archive, read without unpacking anything.
fn description_of(archive: &mut crate::archive::Checked, shown: &Path) -> Result<ModelDescription> {
    let xml = archive
        .read_text("modelDescription.xml")?
        .ok_or_else(|| fail!("{}: no modelDescription.xml in the FMU", shown.display()))?;
    parse_named(&xml, shown)
}

/// Reads an FMU's modelDescription.xml (from a `.fmu` or an extracted folder) without extracting or loading it.
pub fn read_description(path: &Path) -> Result<ModelDescription> {
    read_description_as(path, &path.display().to_string())
}

/// [`read_description`], its errors naming the FMU `shown` (an FMU inside an SSP is shown as the SSP's entry).
pub fn read_description_as(path: &Path, shown: &str) -> Result<ModelDescription> {
    let shown_path = Path::new(shown);
    if path.is_dir() {
        return description_in(path, shown_path);
    }
    if !path.exists() {
        return Err(fail!("{shown}: no such file"));
    }
    description_of(&mut crate::archive::Checked::open_as(path, shown)?, shown_path)
}

/// How pythonfmu FMUs are told apart: they ship the name of their Python module here.
const PYTHONFMU_MARKER: &str = "resources/slavemodule.txt";

/// An FMU ready to instantiate: its files on disk, its description, and its loaded binary.
pub struct Fmu {
    /// The path the FMU was opened from (an archive or a folder).
    pub path: PathBuf,
    /// The FMU as messages name it: the user's file, never a temporary folder.
    pub shown: String,
    /// The folder its files are in (the archive unpacked, or the folder).
    pub root: PathBuf,
    /// Its modelDescription.xml, read.
    pub description: ModelDescription,
    /// The binary of `<CoSimulation>`, if the FMU declares it and ships it for this platform.
    pub co_simulation: Option<Binary>,
    /// The binary of `<ModelExchange>` (loaded once more when both share a modelIdentifier: the same library).
    pub model_exchange: Option<Binary>,
    _extracted: Option<Unpacked>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let id = |b: &Option<Binary>| b.as_ref().map(|b| b.model_identifier.clone());
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("co_simulation", &id(&self.co_simulation))
            .field("model_exchange", &id(&self.model_exchange))
            .finish()
    }
}

impl Fmu {
    /// Opens the FMU at `path` (an `.fmu` archive or an extracted folder) and loads its binaries.
    pub fn open(path: &Path) -> Result<Fmu> {
        Fmu::open_as(path, &path.display().to_string())
    }

    /// Opens the FMU at `path`, which messages call `shown` (an FMU inside an SSP is shown as the SSP's entry).
    pub fn open_as(path: &Path, shown: &str) -> Result<Fmu> {
        if !path.exists() {
            return Err(fail!("{shown}: no such file"));
        }
        // The description first, from the archive itself (checked once, entry by entry): a bad description, or
        // one without a binary for this platform, costs nothing on disk.
        let shown_path = Path::new(shown);
        let (description, archive) = if path.is_dir() {
            (description_in(path, shown_path)?, None)
        } else {
            let mut archive = crate::archive::Checked::open_as(path, shown)?;
            (description_of(&mut archive, shown_path)?, Some(archive))
        };
        let fmi3 = description.is_fmi3();
        if !(description.fmi_version.starts_with("2.") || fmi3) {
            return Err(fail!(
                "{shown}: fmiVersion is \"{}\"; this master runs FMI 2.0 and FMI 3.0 FMUs",
                description.fmi_version
            ));
        }
        let platform = if fmi3 { PLATFORM3 } else { PLATFORM };
        let cs_id = description.co_simulation.as_ref().map(|c| c.model_identifier.clone());
        let me_id = description.model_exchange.as_ref().map(|m| m.model_identifier.clone());
        if cs_id.is_none() && me_id.is_none() {
            let only = if description.scheduled_execution {
                " (only <ScheduledExecution>, which this import does not run)"
            } else {
                ""
            };
            return Err(fail!(
                "{shown}: declares neither <CoSimulation> nor <ModelExchange>{only}: co-simulation and model exchange are run, nothing else"
            ));
        }
        let entry = |id: &str| binary_entry(platform, id);
        let (root, extracted) = match archive {
            None => (path.to_path_buf(), None),
            Some(mut archive) => {
                let shipped = |id: &Option<String>| id.as_ref().is_some_and(|id| archive.size_of(&entry(id)).is_some());
                if !shipped(&cs_id) && !shipped(&me_id) {
                    return Err(missing_binaries(shown, platform, &[&cs_id, &me_id]));
                }
                // Only what an instance uses: the description, this platform's binaries and the resources. An
                // FMU whose binary keeps state across instances gets a private copy for each open, as before the
                // cache: a second load of one file would share that state.
                let binaries = format!("binaries/{platform}/");
                let private = description
                    .co_simulation
                    .as_ref()
                    .is_some_and(|c| c.can_be_instantiated_only_once_per_process)
                    || description.model_exchange.as_ref().is_some_and(|m| m.can_be_instantiated_only_once_per_process);
                let label = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                let unpacked = unpack(&mut archive, &label, private, &|name| {
                    name == "modelDescription.xml" || name.starts_with(&binaries) || name.starts_with("resources/")
                })?;
                (unpacked.path().to_path_buf(), Some(unpacked))
            }
        };
        let present = |id: &Option<String>| id.clone().filter(|id| root.join(entry(id)).exists());
        let (cs_present, me_present) = (present(&cs_id), present(&me_id));
        if cs_present.is_none() && me_present.is_none() {
            return Err(missing_binaries(shown, platform, &[&cs_id, &me_id]));
        }
        let same = cs_present.is_some() && cs_present == me_present;
        let load = |id: &str, cs: bool, me: bool| load_binary(&root, shown, platform, id, (fmi3, cs, me), &description);
        let co_simulation = cs_present.as_deref().map(|id| load(id, true, same)).transpose()?;
        let model_exchange = me_present.as_deref().map(|id| load(id, same, true)).transpose()?;
        Ok(Fmu {
            co_simulation,
            model_exchange,
            path: path.to_path_buf(),
            shown: shown.to_owned(),
            root,
            description,
            _extracted: extracted,
        })
    }

    /// The binary that serves `interface`, if the FMU has it for this platform.
    pub fn binary(&self, interface: crate::instance::Interface) -> Option<&Binary> {
        match interface {
            crate::instance::Interface::CoSimulation => self.co_simulation.as_ref(),
            crate::instance::Interface::ModelExchange => self.model_exchange.as_ref(),
        }
    }

    /// The `file:///` URI of the FMU's resources folder (percent-encoded): FMI 2.0's resourceLocation.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.root.join("resources"))
    }

    /// The resources folder as a path ending in a separator: FMI 3.0's resourcePath.
    pub fn resource_path(&self) -> String {
        let absolute = std::path::absolute(self.root.join("resources")).unwrap_or_else(|_| self.root.join("resources"));
        format!("{}/", absolute.display())
    }
}

/// The archive entry of the binary of modelIdentifier `id` for `platform`.
fn binary_entry(platform: &str, id: &str) -> String {
    format!("binaries/{platform}/{id}.so")
}

/// The error for an FMU none of whose interfaces (modelIdentifiers `ids`) has a binary for `platform`.
fn missing_binaries(shown: &str, platform: &str, ids: &[&Option<String>]) -> crate::error::Error {
    let mut entries: Vec<String> =
        ids.iter().filter_map(|id| id.as_deref()).map(|id| binary_entry(platform, id)).collect();
    entries.dedup();
    fail!("{shown}: no binary for this platform: {} is missing", entries.join(" and "))
}

/// Loads the binary of modelIdentifier `id` under `root` and resolves the functions of the standard (FMI 3.0 or
/// 2.0) and of the interfaces it serves (co-simulation, model exchange); errors name its entry.
fn load_binary(
    root: &Path,
    shown: &str,
    platform: &str,
    id: &str,
    (fmi3, cs, me): (bool, bool, bool),
    description: &ModelDescription,
) -> Result<Binary> {
    let entry = &binary_entry(platform, id);
    let binary = root.join(entry);
    // SAFETY: loading a shared library runs its initialisers; an FMU is trusted code by design.
    let library = unsafe { libloading::Library::new(&binary) }.map_err(|e| {
        let hint = if root.join(PYTHONFMU_MARKER).exists() {
            " (a pythonfmu FMU needs libpython loaded first: cablesim run --preload libpython3.X.so, or LD_PRELOAD)"
        } else {
            ""
        };
        // The loader's message names the file it loaded, in a folder of ours: say the entry instead.
        let why = e.to_string().replace(&format!("{}/", root.display()), "");
        fail!("{shown}: cannot load its binary {entry}: {why}{hint}")
    })?;
    // SAFETY: each symbol is looked up by the standard's name, so has the standard's type (fmi2-sys); the
    // table lives in the same Binary as the library, which is dropped after every instance (Slave owns the Fmu).
    let symbol = |name: &std::ffi::CStr| {
        // SAFETY: only the symbol's address is read; `load` gives it the standard's type for that name.
        unsafe { library.get::<*const std::ffi::c_void>(name.to_bytes_with_nul()) }.ok().map(|symbol| *symbol)
    };
    let missing = |what: &str, name: &str| fail!("{shown}: {what}{entry} does not export {name}");
    let api = if fmi3 {
        // SAFETY: as below; every FMI 3.0 function is optional until the master needs it.
        let functions = unsafe { Fmi3Functions::load(symbol) };
        let needed = FMI3_COMMON.iter().chain(if cs { &FMI3_CO_SIMULATION[..] } else { &[] }).chain(if me {
            &FMI3_MODEL_EXCHANGE[..]
        } else {
            &[]
        });
        let names = functions.exported();
        if let Some(name) = needed.into_iter().find(|n| !names.contains(n)) {
            return Err(missing("", name));
        }
        Api::Fmi3(Box::new(functions))
    } else {
        let optional = |name: &str| may_be_absent2(description, (cs, me), name);
        // SAFETY: as for `symbol`.
        let (functions, mut absent) =
            unsafe { Fmi2Functions::load_allowing(symbol, optional) }.map_err(|name| missing("", name))?;
        let cs = cs
            .then(|| {
                unsafe { Fmi2CsFunctions::load_allowing(symbol, optional) }
                    .map_err(|name| missing("declares <CoSimulation> but ", name))
            })
            .transpose()?
            .map(|(table, lacking)| {
                absent.extend(lacking);
                Box::new(table)
            });
        let me = me
            .then(|| {
                unsafe { Fmi2MeFunctions::load(symbol) }.map_err(|name| missing("declares <ModelExchange> but ", name))
            })
            .transpose()?;
        Api::Fmi2 { functions: Box::new(functions), cs, me: me.map(Box::new), absent }
    };
    Ok(Binary { model_identifier: id.to_owned(), api, _library: library })
}

/// The FMI 2.0 functions cablesim never calls: an FMU may lack them, as OMSimulator's test FMUs and other
/// hand-written ones do (fmpy refuses such an FMU at load).
const NEVER_CALLED2: [&str; 12] = [
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetStringStatus",
];

/// Whether an FMI 2.0 binary serving `(cs, me)` may lack the function `name`: one cablesim never calls; the two
/// status queries it makes after a Discard (their stand-ins answer fmi2Error, and the step then counts as
/// discarded at its start, not as the end of the simulation); fmi2GetDirectionalDerivative where no interface
/// the binary serves declares providesDirectionalDerivative. Every other function must be there.
fn may_be_absent2(description: &ModelDescription, (cs, me): (bool, bool), name: &str) -> bool {
    let declares_derivatives = (cs
        && description.co_simulation.as_ref().is_some_and(|c| c.provides_directional_derivative))
        || (me && description.model_exchange.as_ref().is_some_and(|m| m.provides_directional_derivative));
    NEVER_CALLED2.contains(&name)
        || ["fmi2GetRealStatus", "fmi2GetBooleanStatus"].contains(&name)
        || (name == "fmi2GetDirectionalDerivative" && !declares_derivatives)
}

/// A `file:///` URI for an absolute path, percent-encoding everything but unreserved characters and '/'.
pub fn file_uri(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut uri = String::from("file://");
    for b in absolute.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    #[test]
    fn file_uris_are_percent_encoded() {
        assert_eq!(crate::fmu::file_uri(std::path::Path::new("/tmp/a b/r%s")), "file:///tmp/a%20b/r%25s");
    }
}
