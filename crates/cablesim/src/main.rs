//! cablesim: an FMI 2.0 co-simulation master. `cablesim paper` (the default) runs the paper's scenario on
//! the project's FMUs; `cablesim run` runs any FMU, several FMUs, or an SSP system.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use cablesim::cli::{check_component_name, qualified, split_pair, step_of};
use cablesim::error::{Error, Result};
use cablesim::fmu::read_description;
use cablesim::paper::run_paper;
use cablesim::ssp::SspSystem;
use cablesim::system::{ComponentSpec, ConnectionSpec, CsvWriter, Schedule, System, SystemSpec};
use clap::{Args, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "cablesim",
    version,
    about = "FMI 2.0 co-simulation master for the elastic cable robot (and any FMI 2.0 CS FMU)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Most bytes one .fmu or .ssp may unpack to (K, M, G: powers of 1024); checked from the headers before
    /// anything is written, and again while unpacking.
    #[arg(long, global = true, value_name = "SIZE", default_value = "1G", value_parser = parse_size)]
    max_unpacked: u64,
    /// Most entries one .fmu or .ssp may hold.
    #[arg(long, global = true, value_name = "N", default_value_t = cablesim::archive::DEFAULT_LIMITS.max_entries)]
    max_entries: u64,
}

fn parse_size(text: &str) -> std::result::Result<u64, String> {
    cablesim::archive::parse_size(text)
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's scenario (Figs. 2-4) on the CableRobot system: CSVs, PNG plots and a summary.
    Paper(PaperArgs),
    /// Run one FMU, several connected FMUs, or an SSP system (.ssp, a folder with SystemStructure.ssd, or .ssd).
    Run(RunArgs),
    /// Many runs of a system with parameters on a grid or drawn at random (SPEC.toml): runs.csv, summary.json, plots.
    Sweep(SweepArgs),
}

#[derive(Args)]
struct SweepArgs {
    /// The sweep: system, stop time, fixed values, variants, varied parameters, samples, seed (TOML).
    spec: PathBuf,
    /// Folder for runs.csv, summary.json and the plots.
    #[arg(long, required_unless_present = "dry_run")]
    out: Option<PathBuf>,
    /// Check the spec and print the number of runs as JSON ({"runs": N}), without running any.
    #[arg(long)]
    dry_run: bool,
    /// Only the runs with indices A..B (half-open), for splitting a sweep over machines.
    #[arg(long, value_name = "A..B")]
    runs: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No plots (a chunk of a distributed sweep needs only its rows).
    #[arg(long)]
    no_plots: bool,
    /// Load a shared library with RTLD_GLOBAL first (e.g. libpython3.11.so for pythonfmu FMUs).
    #[arg(long, value_name = "LIB")]
    preload: Vec<PathBuf>,
}

#[derive(Args, Default)]
struct PaperArgs {
    /// The CableRobot system (default: target/fmu/CableRobot.ssp, beside this executable's target folder).
    #[arg(long)]
    ssp: Option<PathBuf>,
    /// Folder for the CSVs and plots.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Jacobi stepping instead of Gauss-Seidel.
    #[arg(long)]
    jacobi: bool,
}

#[derive(Args)]
struct RunArgs {
    /// An .ssp/.ssd/system folder, or one or more .fmu files (or extracted FMU folders).
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Stop time (default: the system's or first FMU's default experiment).
    #[arg(long)]
    stop: Option<f64>,
    /// Start time.
    #[arg(long)]
    start: Option<f64>,
    /// Communication step, the base step of a multi-rate system (default: the system's osp:FixedStepAlgorithm
    /// baseStepSize, else the first FMU's DefaultExperiment stepSize).
    #[arg(long)]
    step: Option<f64>,
    /// One component's own communication step, a multiple of the base step (overrides its osp:StepSizeHint).
    #[arg(long = "step-of", value_name = "COMPONENT=SECONDS")]
    step_of: Vec<String>,
    /// Jacobi stepping instead of Gauss-Seidel.
    #[arg(long, conflicts_with = "sampled")]
    jacobi: bool,
    /// Jacobi as libcosim and fmpy's simulate_ssp step: every output read before any input is set, so direct
    /// feedthrough does not settle (to reproduce their runs).
    #[arg(long)]
    sampled: bool,
    /// A connection between FMUs given on the command line: from_component.var=to_component.var.
    #[arg(long = "connect", value_name = "A.OUT=B.IN")]
    connections: Vec<String>,
    /// A start value or parameter: component.var=value (or var=value with one FMU).
    #[arg(long = "set", value_name = "C.VAR=VALUE")]
    values: Vec<String>,
    /// Variables to record, comma separated component.var (default: every output).
    #[arg(long, value_delimiter = ',')]
    outputs: Option<Vec<String>>,
    /// The result CSV, written as the run goes (via <csv>.partial, renamed once the run has succeeded).
    #[arg(long, default_value = "results.csv")]
    csv: PathBuf,
    /// Record every k-th communication point (the first and the last are always recorded).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    output_interval: u64,
    /// Print every log message of the FMUs.
    #[arg(long)]
    log: bool,
    /// The component name of each FMU, in the order of the FMUs (default: the file name without `.fmu`, or the
    /// folder name of an extracted FMU).
    #[arg(long = "name", value_name = "NAME")]
    names: Vec<String>,
    /// Name components after their FMU's modelIdentifier instead of their file.
    #[arg(long)]
    identifier_names: bool,
    /// Load a shared library with RTLD_GLOBAL first (e.g. libpython3.11.so for pythonfmu FMUs).
    #[arg(long, value_name = "LIB")]
    preload: Vec<PathBuf>,
}

fn default_ssp() -> PathBuf {
    let local = PathBuf::from("target/fmu/CableRobot.ssp");
    if local.exists() {
        return local;
    }
    std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().and_then(Path::parent).map(|target| target.join("fmu/CableRobot.ssp")))
        .unwrap_or(local)
}

fn paper(args: PaperArgs) -> Result<()> {
    let ssp = args.ssp.unwrap_or_else(default_ssp);
    if !ssp.exists() {
        return Err(Error(format!("{}: no such file (build it with `cargo xtask fmu`)", ssp.display())));
    }
    let schedule = if args.jacobi { Schedule::Jacobi } else { Schedule::GaussSeidel };
    let (summaries, json) = run_paper(&ssp, &args.out, schedule)?;
    for summary in summaries {
        println!("{summary}");
    }
    println!("wrote {}", json.display());
    Ok(())
}

/// A component's default name: its file's stem (`A.fmu` is `A`), or the name of an extracted FMU's folder.
fn component_name(path: &Path) -> Result<String> {
    let name = if path.is_dir() { path.file_name() } else { path.file_stem() };
    name.map(|n| n.to_string_lossy().into_owned()).filter(|n| !n.is_empty()).ok_or_else(|| {
        Error(format!("{}: cannot name a component after this path; give it one with --name", path.display()))
    })
}

/// Loads each library globally, for FMUs that expect it in the process (pythonfmu's need libpython).
fn preload(libs: &[PathBuf]) -> Result<()> {
    for lib in libs {
        // SAFETY: loading a library the user named; kept loaded for the whole run.
        let l = unsafe {
            libloading::os::unix::Library::open(
                Some(lib),
                libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
            )
        }
        .map_err(|e| Error(format!("--preload {}: {e}", lib.display())))?;
        std::mem::forget(l);
    }
    Ok(())
}

fn run(args: RunArgs) -> Result<()> {
    preload(&args.preload)?;
    let first = &args.inputs[0];
    let is_system =
        first.extension().is_some_and(|e| e == "ssp" || e == "ssd") || first.join("SystemStructure.ssd").exists();
    // The system's own start and stop, and the first FMU's description for the remaining defaults.
    let (mut components, mut connections, system_start, system_stop, system_step, first_description, _system_keepalive);
    if is_system {
        if args.inputs.len() > 1 {
            return Err(Error("give one SSP system, or FMUs only".into()));
        }
        let system = SspSystem::open(first)?;
        components = system.component_specs();
        connections = system.connection_specs();
        (system_start, system_stop, system_step) = (system.start_time, system.stop_time, system.base_step);
        first_description = read_description(&components[0].fmu)?;
        _system_keepalive = Some(system);
    } else {
        components = vec![];
        let mut descriptions = vec![];
        if args.names.len() > args.inputs.len() {
            return Err(Error(format!(
                "{} --name options for {} FMUs: give at most one per FMU, in the order of the FMUs",
                args.names.len(),
                args.inputs.len()
            )));
        }
        for (k, path) in args.inputs.iter().enumerate() {
            let description = read_description(path)?;
            let name = match args.names.get(k) {
                Some(name) => name.clone(),
                None if args.identifier_names => description
                    .co_simulation
                    .as_ref()
                    .map(|c| c.model_identifier.clone())
                    .unwrap_or_else(|| description.model_name.clone()),
                None => component_name(path)?,
            };
            check_component_name(&name, path)?;
            if let Some(other) = components.iter().find(|c: &&ComponentSpec| c.name == name) {
                return Err(Error(format!(
                    "{} and {} would both be component \"{name}\": name each FMU with --name, in the order of the FMUs (e.g. --name {name} --name {name}2)",
                    other.fmu.display(),
                    path.display()
                )));
            }
            components.push(ComponentSpec { name, fmu: path.clone(), values: vec![], step: None });
            descriptions.push(description);
        }
        connections = vec![];
        (system_start, system_stop, system_step) = (None, None, None);
        first_description = descriptions.swap_remove(0);
        _system_keepalive = None;
    }
    let de = &first_description.default_experiment;
    let start = args.start.or(system_start).or(de.start_time).unwrap_or(0.0);
    let stop = args.stop.or(system_stop).or(de.stop_time).unwrap_or(start + 1.0);
    let step = args.step.or(system_step).or(de.step_size).unwrap_or((stop - start) / 500.0);
    for text in &args.step_of {
        let (name, seconds) = step_of(text)?;
        let component = components
            .iter_mut()
            .find(|c| c.name == name)
            .ok_or_else(|| Error(format!("--step-of {text}: unknown component {name}")))?;
        component.step = Some(seconds);
    }
    let single = (components.len() == 1).then(|| components[0].name.clone());
    for c in &args.connections {
        let (from, to) = split_pair(c, "--connect")?;
        connections.push(ConnectionSpec {
            from: qualified(&from, None, "--connect")?,
            to: qualified(&to, None, "--connect")?,
        });
    }
    for v in &args.values {
        let (target, value) = split_pair(v, "--set")?;
        let (c, var) = qualified(&target, single.as_deref(), "--set")?;
        let comp = components
            .iter_mut()
            .find(|x| x.name == c)
            .ok_or_else(|| Error(format!("--set {v}: unknown component {c}")))?;
        comp.values.push((var, value));
    }
    let outputs = args
        .outputs
        .map(|names| {
            names
                .iter()
                .map(|n| qualified(n, single.as_deref(), "--outputs").map(|(c, v)| format!("{c}.{v}")))
                .collect::<Result<Vec<_>>>()
        })
        .transpose()?;
    let spec = SystemSpec {
        components,
        connections,
        start,
        stop,
        step,
        schedule: if args.jacobi {
            Schedule::Jacobi
        } else if args.sampled {
            Schedule::Sampled
        } else {
            Schedule::GaussSeidel
        },
        outputs,
        log_all: args.log,
        progress: true,
        output_interval: args.output_interval,
    };
    let mut system = System::new(spec)?;
    let columns = system.recorded_names()?.len() + 1;
    // Rows stream to <csv>.partial, which becomes <csv> only once the run has succeeded. A run that an FMU
    // ends with an error keeps its rows as <stem>.incomplete.csv; an interrupted one keeps nothing.
    let mut csv = CsvWriter::create(&args.csv)?;
    match system.run(&mut csv) {
        Ok(_) => {}
        Err(e) if cablesim::interrupt::is_set() => return Err(e),
        Err(e) => {
            let kept = args.csv.with_extension("incomplete.csv");
            return Err(match csv.keep_incomplete(&kept) {
                Ok(rows) if rows > 0 => Error(format!(
                    "{e}\nthe {rows} rows recorded before it are in {} (its last row is the last good time)",
                    kept.display()
                )),
                _ => e,
            });
        }
    }
    let rows = csv.finish()?;
    println!("wrote {} ({rows} rows, {columns} columns)", args.csv.display());
    Ok(())
}

fn sweep(args: SweepArgs) -> Result<bool> {
    use cablesim::sweep::{self, Plan, INTERRUPTED};
    use std::sync::atomic::Ordering;
    preload(&args.preload)?;
    let plan = Plan::from_file(&args.spec, default_ssp())?;
    if args.dry_run {
        println!("{{\"runs\": {}}}", plan.runs());
        return Ok(true);
    }
    let out = args.out.clone().expect("clap requires --out without --dry-run");
    let range = match &args.runs {
        Some(text) => sweep::parse_range(text, plan.runs())?,
        None => 0..plan.runs(),
    };
    std::fs::create_dir_all(&out).map_err(|e| Error(format!("{}: {e}", out.display())))?;
    // Ctrl-C or SIGTERM (caught since main): no new runs start; the finished ones are written as usual.
    let total = range.end - range.start;
    let began = std::time::Instant::now();
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let last = std::sync::Mutex::new(began);
    let progress = |done: u64| {
        let Ok(mut last) = last.lock() else { return };
        if terminal && (last.elapsed().as_millis() >= 200 || done == total) {
            *last = std::time::Instant::now();
            let rate = done as f64 / began.elapsed().as_secs_f64().max(1e-9);
            let eta = (total - done) as f64 / rate.max(1e-9);
            eprint!("\r{done}/{total} runs, {rate:.0} runs/s, ETA {eta:.0} s   ");
        }
    };
    let rows = plan.execute(range, args.threads, &progress)?;
    if terminal {
        eprintln!();
    }
    let interrupted = INTERRUPTED.load(Ordering::SeqCst);
    sweep::write_runs(&out.join("runs.csv"), &plan, &rows)?;
    sweep::write_summary(&out.join("summary.json"), &plan, &rows, interrupted)?;
    let plots = if args.no_plots { vec![] } else { sweep::write_plots(&out, &plan, &rows)? };
    let seconds = began.elapsed().as_secs_f64();
    println!(
        "{} runs in {seconds:.1} s ({:.0} runs/s); wrote {} and {}",
        rows.len(),
        rows.len() as f64 / seconds.max(1e-9),
        out.join("runs.csv").display(),
        out.join("summary.json").display()
    );
    for p in plots {
        println!("wrote {}", p.display());
    }
    if interrupted {
        eprintln!("cablesim: interrupted: {} of {total} runs finished and written", rows.len());
    }
    Ok(!interrupted)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    cablesim::archive::set_limits(cablesim::archive::Limits {
        max_unpacked: cli.max_unpacked,
        max_entries: cli.max_entries,
    });
    // Ctrl-C and SIGTERM become an error that unwinds: temporary folders and partial CSVs are removed.
    cablesim::interrupt::install();
    let result = match cli.command {
        None => paper(PaperArgs { out: PathBuf::from("out/paper"), ..Default::default() }),
        Some(Command::Paper(a)) => paper(a),
        Some(Command::Run(a)) => run(a),
        Some(Command::Sweep(a)) => match sweep(a) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(130),
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(_) if cablesim::interrupt::is_set() => {
            eprintln!(
                "cablesim: interrupted; nothing was written under the target names and the temporary files are removed"
            );
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("cablesim: {e}");
            ExitCode::FAILURE
        }
    }
}
