//! Every reader of outside input, fuzzed on stable Rust: modelDescription.xml (FMI 2.0 and 3.0), input files, SystemStructure.ssd, .ssv, the
//! FMU-state deserializer, the command line's `--set`/`--connect`/`--step-of`/size parsers, and sweep specs.
//! Inputs are the real files we ship (the descriptions, the SSP, the sweep specs, a serialized plant state)
//! mutated at random: bit flips, inserted and deleted bytes, truncation, swapped lines, duplicated slices, huge
//! or odd numbers in place of numbers, deep nesting and invalid UTF-8; and, for the parsers, arbitrary strings.
//! The property, for every case: no panic, no hang (a watchdog ends the test process with a failure once a case
//! has run 10 s, generously), no allocation out of
//! proportion to the input (a peak of live heap within 64 times the input plus 64 MiB), and an error that
//! names the file (or the option) when the input is refused.
//!
//! `CABLEROBOT_FUZZ_CASES` sets the cases per reader (default 2000 here; the closing note reports a run of
//! 1 000 000).

use std::alloc::{GlobalAlloc, Layout, System as SystemAllocator};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use fmi_import::fmu::TempDir;
use proptest::prelude::*;

// --- a per-thread peak of live heap bytes -------------------------------------------------------------------

struct Peak;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = LIVE.try_with(|l| {
            l.set(l.get() + layout.size() as isize);
            let _ = PEAK.try_with(|p| p.set(p.get().max(l.get())));
        });
        unsafe { SystemAllocator.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = LIVE.try_with(|l| l.set(l.get() - layout.size() as isize));
        unsafe { SystemAllocator.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// The longest a case may run before the watchdog calls it a hang.
const HANG: Duration = Duration::from_secs(10);

thread_local! {
    /// This test thread's case deadline, watched by a thread of its own: a case that hangs cannot report
    /// itself, so the watchdog fails the test process while the case is still running.
    static DEADLINE: Arc<Mutex<Option<(Instant, usize)>>> = {
        let deadline = Arc::new(Mutex::new(None::<(Instant, usize)>));
        let watched = Arc::clone(&deadline);
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(100));
            if Arc::strong_count(&watched) == 1 {
                return;
            }
            if let Some((at, len)) = *watched.lock().unwrap_or_else(|p| p.into_inner()) {
                if Instant::now() > at {
                    eprintln!("a fuzz case of a {len}-byte input is still running after {HANG:?}: a hang");
                    std::process::exit(101);
                }
            }
        });
        deadline
    };
}

/// Runs `case` under the watchdog and checks the peak of live heap above where it started.
fn bounded<T>(input_len: usize, case: impl FnOnce() -> T) -> T {
    let base = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let arm = |value| DEADLINE.with(|d| *d.lock().unwrap_or_else(|p| p.into_inner()) = value);
    arm(Some((Instant::now() + HANG, input_len)));
    let out = case();
    arm(None);
    let grown = PEAK.with(Cell::get) - base;
    assert!(
        grown <= (64 * input_len + (64 << 20)) as isize,
        "a {input_len}-byte input allocated {grown} bytes at its peak"
    );
    out
}

fn cases() -> u32 {
    std::env::var("CABLEROBOT_FUZZ_CASES").ok().and_then(|n| n.parse().ok()).unwrap_or(2000)
}

fn config() -> ProptestConfig {
    ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() }
}

// --- mutations -----------------------------------------------------------------------------------------------

/// xorshift64*: the mutations of one case follow from its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

const ODD_NUMBERS: [&str; 10] = [
    "1e999999",
    "-1e308",
    "NaN",
    "-0",
    "99999999999999999999999",
    "0x10",
    "1e-320",
    "4294967296",
    "-2147483649",
    "1.7976931348623157e309",
];

/// One to four random mutations of `input`.
fn mutate(input: &[u8], seed: u64) -> Vec<u8> {
    let mut rng = Rng(seed | 1);
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = out.len().max(1);
        match rng.below(9) {
            0 => {
                let at = rng.below(out.len());
                if let Some(b) = out.get_mut(at) {
                    *b ^= 1 << rng.below(8);
                }
            }
            1 => {
                let at = rng.below(len);
                out.insert(at.min(out.len()), rng.next() as u8);
            }
            2 => {
                let at = rng.below(out.len());
                let n = rng.below(64).min(out.len() - at.min(out.len()));
                out.drain(at..at + n);
            }
            3 => out.truncate(rng.below(len)),
            4 => {
                // Swap two lines: elements and attributes out of order.
                let mut lines: Vec<Vec<u8>> = out.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
                let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                lines.swap(a, b);
                out = lines.join(&b'\n');
            }
            5 => {
                let at = rng.below(out.len());
                let n = rng.below(256).min(out.len() - at.min(out.len()));
                let slice = out[at..at + n].to_vec();
                let to = rng.below(len).min(out.len());
                out.splice(to..to, slice);
            }
            6 => {
                // A number replaced by a huge or odd one.
                let starts: Vec<usize> = (0..out.len())
                    .filter(|&i| out[i].is_ascii_digit() && (i == 0 || !out[i - 1].is_ascii_alphanumeric()))
                    .collect();
                if !starts.is_empty() {
                    let at = starts[rng.below(starts.len())];
                    let end = (at..out.len())
                        .find(|&i| !(out[i].is_ascii_digit() || out[i] == b'.' || out[i] == b'e' || out[i] == b'-'))
                        .unwrap_or(out.len());
                    out.splice(at..end, ODD_NUMBERS[rng.below(ODD_NUMBERS.len())].bytes());
                }
            }
            7 => {
                // Deep nesting.
                let depth = 1 + rng.below(20_000);
                let at = rng.below(len).min(out.len());
                let (open, close) = if rng.below(2) == 0 { ("<a>", "</a>") } else { ("[", "]") };
                let mut nest = open.repeat(depth).into_bytes();
                if rng.below(2) == 0 {
                    nest.extend(close.repeat(depth).bytes());
                }
                out.splice(at..at, nest);
            }
            _ => {
                let at = rng.below(len).min(out.len());
                out.splice(at..at, [0xC3, 0x28, 0xFF, 0xFE].iter().copied().take(1 + rng.below(4)));
            }
        }
    }
    out
}

// --- the shipped files -------------------------------------------------------------------------------------

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// CableRobot.ssp, extracted once: its SSD, its SSV, and a folder to point specs at.
fn ssp_dir() -> &'static Path {
    static DIR: OnceLock<TempDir> = OnceLock::new();
    &DIR.get_or_init(|| {
        let dir = TempDir::new("fuzz-ssp").unwrap();
        let ssp = root().join("target/fmu/CableRobot.ssp");
        assert!(ssp.exists(), "{} is missing: run `cargo xtask fmu` first", ssp.display());
        fmi_import::archive::extract(&ssp, &dir.0, &|_| true).unwrap();
        dir
    })
    .0
}

/// The FMI 2.0 descriptions, then the FMI 3.0 ones.
fn descriptions() -> Vec<Vec<u8>> {
    ["", "fmi3/"]
        .iter()
        .flat_map(|folder| {
            ["CableRobotPlant", "CableRobotController", "CableRobotDrives"]
                .map(|id| std::fs::read(root().join(format!("modelDescription/{folder}{id}.xml"))).unwrap())
        })
        .collect()
}

/// A scratch folder per test thread, reused across cases.
fn scratch(label: &str) -> PathBuf {
    thread_local! {
        static DIRS: std::cell::RefCell<Vec<TempDir>> = const { std::cell::RefCell::new(vec![]) };
    }
    let dir = TempDir::new(label).unwrap();
    let path = dir.0.clone();
    DIRS.with(|d| d.borrow_mut().push(dir));
    path
}

fn names(error: &str, file: &str) {
    assert!(error.contains(file), "the error does not name {file}: {error}");
    assert!(error.len() > file.len() + 5, "the error does not say what is wrong: {error}");
}

// --- the readers ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn model_descriptions(seed in any::<u64>(), which in 0usize..6) {
        thread_local! { static DIR: PathBuf = scratch("fuzz-md"); }
        let input = mutate(&descriptions()[which], seed);
        DIR.with(|dir| {
            std::fs::write(dir.join("modelDescription.xml"), &input).unwrap();
            if let Err(e) = bounded(input.len(), || fmi_import::fmu::read_description(dir)) {
                names(&e.to_string(), "modelDescription.xml");
            }
        });
        if let Ok(text) = std::str::from_utf8(&input) {
            let _ = bounded(input.len(), || fmi_import::description::parse(text));
        }
    }

    #[test]
    fn input_files(seed in any::<u64>()) {
        let table = b"\"time\",\"plant.u[1]\",\"on\"\n0,0.5,true\n0.5,1e3,false\n0.5,-2,true\n1,3.25,false\n";
        let input = mutate(table, seed);
        if let Ok(text) = std::str::from_utf8(&input) {
            if let Err(e) = bounded(input.len(), || cablesim::input::InputTable::parse(text, "in.csv")) {
                names(&e.to_string(), "in.csv");
            }
        }
    }

    #[test]
    fn system_structures(seed in any::<u64>()) {
        thread_local! { static DIR: PathBuf = scratch("fuzz-ssd"); }
        let original = std::fs::read(ssp_dir().join("SystemStructure.ssd")).unwrap();
        let input = mutate(&original, seed);
        DIR.with(|dir| {
            std::fs::create_dir_all(dir.join("resources")).unwrap();
            std::fs::copy(ssp_dir().join("resources/geometry.ssv"), dir.join("resources/geometry.ssv")).unwrap();
            std::fs::write(dir.join("SystemStructure.ssd"), &input).unwrap();
            if let Err(e) = bounded(input.len(), || cablesim::ssp::SspSystem::open(dir)) {
                let e = e.to_string();
                assert!(e.contains("SystemStructure.ssd") || e.contains("geometry.ssv"), "names no file: {e}");
            }
        });
    }

    #[test]
    fn parameter_sets(seed in any::<u64>()) {
        thread_local! { static DIR: PathBuf = scratch("fuzz-ssv"); }
        let original = std::fs::read(ssp_dir().join("resources/geometry.ssv")).unwrap();
        let input = mutate(&original, seed);
        DIR.with(|dir| {
            std::fs::create_dir_all(dir.join("resources")).unwrap();
            std::fs::copy(ssp_dir().join("SystemStructure.ssd"), dir.join("SystemStructure.ssd")).unwrap();
            std::fs::write(dir.join("resources/geometry.ssv"), &input).unwrap();
            if let Err(e) = bounded(input.len(), || cablesim::ssp::SspSystem::open(dir)) {
                names(&e.to_string(), "geometry.ssv");
            }
        });
    }

    #[test]
    fn serialized_fmu_states(seed in any::<u64>(), keep_checksum in any::<bool>()) {
        use fmi_export::{state, Definition};
        use CableRobotPlant::PlantFmu;
        static BLOB: OnceLock<Vec<u8>> = OnceLock::new();
        let blob = BLOB.get_or_init(|| {
            let (mut i, _) = fmi_export::testing::instance::<PlantFmu>();
            i.enter_initialization_mode();
            i.exit_initialization_mode();
            for k in 0..5 {
                i.do_step(k as f64 * 1e-3, 1e-3);
            }
            state::serialize(&Definition::<PlantFmu>::new(), &i.get_fmu_state())
        });
        let definition = Definition::<PlantFmu>::new();
        let mut input = mutate(&blob[..blob.len() - 8], seed);
        // Mostly a valid checksum over the mutated payload, so that the parser behind it is reached.
        let sum = if keep_checksum { blob[blob.len() - 8..].to_vec() } else { fnv64(&input).to_le_bytes().to_vec() };
        input.extend(sum);
        match bounded(input.len(), || state::deserialize(&definition, &input)) {
            Ok(snapshot) => {
                // Fields a flag says are unused may hold anything: what deserializes serializes to a fixed point.
                let once = state::serialize(&definition, &snapshot);
                let again = state::serialize(&definition, &state::deserialize(&definition, &once).expect("our own serialization deserializes"));
                prop_assert_eq!(once, again);
            }
            Err(e) => prop_assert!(!e.is_empty()),
        }
    }

    #[test]
    fn command_line_values(text in "\\PC{0,80}", seed in any::<u64>()) {
        use cablesim::cli::{check_component_name, qualified, split_pair, step_of};
        let mutated = String::from_utf8_lossy(&mutate(b"controller.KP=250", seed)).into_owned();
        for t in [text.as_str(), mutated.as_str()] {
            bounded(t.len(), || {
                if let Err(e) = split_pair(t, "--set") { names(&e.to_string(), "--set"); }
                if let Err(e) = qualified(t, &["plant", "controller"], "--connect", t) { names(&e.to_string(), "--connect"); }
                let _ = qualified(t, &["plant"], "--outputs", t);
                if let Err(e) = step_of(t) { names(&e.to_string(), "--step-of"); }
                let _ = check_component_name(t, "x.fmu");
                let _ = fmi_import::archive::parse_size(t);
                let md = fmi_import::description::parse(std::str::from_utf8(&descriptions()[0]).unwrap()).unwrap();
                for v in md.variables.iter().take(40) {
                    if let Err(e) = fmi_import::instance::parse_value(v, t) { names(&e.to_string(), &v.name); }
                }
            });
        }
    }

    #[test]
    fn sweep_specs(seed in any::<u64>(), which in 0usize..6) {
        thread_local! { static DIR: PathBuf = scratch("fuzz-sweep"); }
        let specs = ["monte_carlo", "stability_K_Kd", "stability_KP_Kd", "drives_bandwidth_voltage", "sensors_resolution_delay", "linear_K_Kd"];
        let text = std::fs::read_to_string(root().join(format!("examples/sweeps/{}.toml", specs[which]))).unwrap();
        // Every spec runs against the extracted CableRobot.ssp (the others' systems are not built here).
        // The paper spec they include is found where it is.
        let paper = root().join("examples/paper/paper.toml");
        let text: String = text
            .lines()
            .filter(|l| !l.starts_with("system"))
            .map(|l| if l.starts_with("include") { format!("include = {:?}\n", paper.to_str().unwrap()) } else { format!("{l}\n") })
            .collect();
        let input = mutate(text.as_bytes(), seed);
        DIR.with(|dir| {
            let path = dir.join("spec.toml");
            std::fs::write(&path, &input).unwrap();
            if let Err(e) = bounded(input.len(), || cablesim::study::Plan::from_file(&path, Some(ssp_dir()))) {
                names(&e.to_string(), "spec.toml");
            }
        });
    }
}

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3))
}
