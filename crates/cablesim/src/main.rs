//! cablesim: an FMI 2.0 and FMI 3.0 master (co-simulation, and model exchange it integrates itself). `cablesim run` runs one FMU, several connected FMUs or an SSP
//! system; `cablesim sweep` runs a study spec; `cablesim info` lists an FMU's or a system's variables; `cablesim linearize` gives a system's linear model
//! and modes at an operating point.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use cablesim::error::{Error, Result};
use cablesim::info::{listings, system_table, table};
use cablesim::run::RunOptions;
use cablesim::sinks::CsvWriter;
use cablesim::study::output::{prepare_out, status_counts, write_runs, write_summary};
use cablesim::study::plots::write_plots;
use cablesim::study::{parse_range, Plan, RunStatus};
use cablesim::system::{Event, OnDiscard, Schedule};
use clap::{Args, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "cablesim",
    version,
    about = "An FMI 2.0 and FMI 3.0 master (co-simulation and model exchange): runs FMUs and SSP systems, and studies of them from a spec",
    arg_required_else_help = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Most bytes one .fmu or .ssp may unpack to (K, M, G: powers of 1024); checked from the headers before
    /// anything is written, and again while unpacking.
    #[arg(long, global = true, value_name = "SIZE", default_value = "1G", value_parser = parse_size)]
    max_unpacked: u64,
    /// Most entries one .fmu or .ssp may hold.
    #[arg(long, global = true, value_name = "N", default_value_t = fmi_import::archive::DEFAULT_LIMITS.max_entries)]
    max_entries: u64,
    /// Where .fmu and .ssp archives are unpacked once and reused (by content), or `off` for a temporary folder
    /// per open. Default: $CABLESIM_CACHE, else $XDG_CACHE_HOME/cablesim, else ~/.cache/cablesim.
    #[arg(long, global = true, value_name = "DIR|off")]
    cache: Option<PathBuf>,
    /// The unpack cache's size limit (K, M, G): the least recently used entries go beyond it.
    /// Default: $CABLESIM_CACHE_SIZE, else 1G.
    #[arg(long, global = true, value_name = "SIZE", value_parser = parse_size)]
    cache_size: Option<u64>,
}

fn parse_size(text: &str) -> std::result::Result<u64, String> {
    fmi_import::archive::parse_size(text)
}

#[derive(Subcommand)]
enum Command {
    /// Run one FMU, several connected FMUs, or an SSP system (.ssp, a folder with SystemStructure.ssd, or .ssd).
    Run(RunArgs),
    /// Run a study (SPEC.toml): a system many times, parameters on a grid or drawn at random, each run measured
    /// and judged as the spec says; writes runs.csv, summary.json and plots.
    Sweep(SweepArgs),
    /// List the variables of an FMU or of every component of an SSP system.
    Info(InfoArgs),
    /// Import as the FMI cross-check does: run every FMU of a vendor tree (VENDOR/fmus/<2.0|3.0>/<cs|me>/<platform>/
    /// <tool>/<version>/<Model>/) as its options and input file say, and write the results tree
    /// (OUT/results/…/cablesim/<version>/<tool>/<version>/<Model>/: <Model>_out.csv, ReadMe.txt, and `passed` where
    /// the cross-check's rule passes the result against the reference).
    CrossCheck(CrossCheckArgs),
    /// Linearize a system of model-exchange FMUs at an operating point (the state at --at, simulated there, or
    /// the start): each component's A, B, C, D from its directional derivatives (else central differences),
    /// coupled through the connections into the closed loop's, continuous or sampled (--sampled); prints the
    /// modes and a verdict, and writes the matrices (CSV, JSON), a pole plot and a Bode plot into --out.
    Linearize(LinearizeArgs),
}

/// The system and how it is set up: what `run` and `linearize` take alike.
#[derive(Args)]
struct SystemArgs {
    /// An .ssp/.ssd/system folder, or one or more .fmu files (or extracted FMU folders).
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Start time (default: the system's DefaultExperiment startTime, else the first FMU's, else 0).
    #[arg(long)]
    start: Option<f64>,
    /// Communication step, the base step of a multi-rate system (default: the system's osp:FixedStepAlgorithm
    /// baseStepSize, else the first FMU's DefaultExperiment stepSize, else (stop - start) / 500, said when it
    /// applies).
    #[arg(long)]
    step: Option<f64>,
    /// One component's own communication step, a multiple of the base step (overrides its osp:StepSizeHint;
    /// in `linearize`, a sampled component's period).
    #[arg(long = "step-of", value_name = "COMPONENT=SECONDS")]
    step_of: Vec<String>,
    /// A connection between FMUs given on the command line: from_component.var=to_component.var.
    #[arg(long = "connect", value_name = "A.OUT=B.IN")]
    connections: Vec<String>,
    /// A start value or parameter: component.var=value (or var=value with one FMU).
    #[arg(long = "set", value_name = "C.VAR=VALUE")]
    values: Vec<String>,
    /// The relative tolerance: the model-exchange solver's (its absolute tolerance is this times each state's
    /// nominal; default: the strictest DefaultExperiment tolerance of the model-exchange components, else 1e-8), and the one given to each co-simulation FMU's own solver (default: the FMU's
    /// DefaultExperiment tolerance, as fmpy gives it).
    #[arg(long)]
    tolerance: Option<f64>,
    /// The model-exchange solver: dormand-prince (explicit, for models that are not stiff) or bdf (implicit,
    /// orders 1 to 5, for stiff models such as chemical kinetics or very stiff springs).
    #[arg(long, value_enum, default_value_t = cablesim::continuous::Solver::DormandPrince)]
    solver: cablesim::continuous::Solver,
    /// The component name of each FMU, in the order of the FMUs (default: the file name without `.fmu`, or the
    /// folder name of an extracted FMU).
    #[arg(long = "name", value_name = "NAME")]
    names: Vec<String>,
}

impl SystemArgs {
    /// These options as the library takes them, every other one at its default.
    fn run_options(&self) -> RunOptions {
        let mut o = RunOptions::new(self.inputs.clone());
        (o.start, o.step, o.step_of) = (self.start, self.step, self.step_of.clone());
        (o.connections, o.values) = (self.connections.clone(), self.values.clone());
        (o.tolerance, o.solver, o.names) = (self.tolerance, self.solver, self.names.clone());
        o
    }
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct LinearizeArgs {
    #[command(flatten)]
    system: SystemArgs,
    /// The operating point: the state the system reaches at this time (default: its start).
    #[arg(long)]
    at: Option<f64>,
    /// External inputs, the columns of B and D (comma separated component.var; an array's name takes every
    /// element): inputs no connection feeds.
    #[arg(long, value_delimiter = ',')]
    inputs_of: Vec<String>,
    /// Outputs, the rows of C and D (comma separated component.var).
    #[arg(long, value_delimiter = ',')]
    outputs: Vec<String>,
    /// Components sampled at their communication step (comma separated names or patterns): the sampled loop,
    /// their outputs held and their inputs read every period, the rest continuous in between.
    #[arg(long, value_delimiter = ',')]
    sampled: Vec<String>,
    /// The frequency response to plot: INPUT,OUTPUT, one of --inputs-of and one of --outputs (default: the
    /// first of each, when both are given).
    #[arg(long, value_name = "INPUT,OUTPUT")]
    bode: Option<String>,
    /// Folder for A.csv, B.csv, C.csv, D.csv, linearization.json, poles.png and bode.csv/bode.png.
    #[arg(long, default_value = "linearization")]
    out: PathBuf,
}

#[derive(Args)]
struct CrossCheckArgs {
    /// The vendor tree (the folder that holds `fmus/`).
    vendor: PathBuf,
    /// Where the results tree goes (it holds `results/`).
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Exit 0 even when a model did not pass (by default any model that failed to run or did not pass makes the
    /// exit status 1, after the whole tree is written).
    #[arg(long)]
    allow_failures: bool,
    /// Load a shared library with RTLD_GLOBAL first (e.g. libpython3.11.so for pythonfmu FMUs).
    #[arg(long)]
    preload: Vec<PathBuf>,
}

#[derive(Args)]
struct InfoArgs {
    /// .fmu files, extracted FMU folders or SSP systems.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
}

#[derive(Args)]
struct SweepArgs {
    /// The study: system, run, fixed values, variants, varied parameters, metrics, pass criteria, plots (TOML).
    spec: PathBuf,
    /// Folder for runs.csv, summary.json and the plots. A folder that holds this spec's earlier results gets them
    /// replaced; another study's are refused unless --force.
    #[arg(long, required_unless_present_any = ["dry_run", "resolved"])]
    out: Option<PathBuf>,
    /// Replace another study's results in --out (runs.csv, summary.json and the plots it lists; nothing else).
    #[arg(long)]
    force: bool,
    /// The system (an SSP, or one FMU), instead of the spec's.
    #[arg(long)]
    system: Option<PathBuf>,
    /// Check the spec and print the number of runs as JSON ({"runs": N}), without running any.
    #[arg(long)]
    dry_run: bool,
    /// Print the spec with what it includes merged in and the system's path made absolute (what a cluster's
    /// workers are sent), without running anything.
    #[arg(long)]
    resolved: bool,
    /// Only the runs with indices A..B (half-open), for splitting a sweep over machines.
    #[arg(long, value_name = "A..B")]
    runs: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No plots (a chunk of a distributed sweep needs only its rows).
    #[arg(long)]
    no_plots: bool,
    /// Exit 0 even when runs failed or were discarded (they are rows of runs.csv either way).
    #[arg(long)]
    allow_failures: bool,
    /// Load a shared library with RTLD_GLOBAL first (e.g. libpython3.11.so for pythonfmu FMUs).
    #[arg(long, value_name = "LIB")]
    preload: Vec<PathBuf>,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct RunArgs {
    #[command(flatten)]
    system: SystemArgs,
    /// Stop time (default: the system's DefaultExperiment stopTime, else the first FMU's, else start + 1 s, said
    /// when it applies).
    #[arg(long)]
    stop: Option<f64>,
    /// Jacobi stepping instead of Gauss-Seidel.
    #[arg(long, conflicts_with = "sampled")]
    jacobi: bool,
    /// Jacobi as libcosim and fmpy's simulate_ssp step: every output read before any input is set, so direct
    /// feedthrough does not settle (to reproduce their runs).
    #[arg(long)]
    sampled: bool,
    /// Input signals over time, the FMI cross-check's <Model>_in.csv: a "time" column, then one column per input
    /// (component.var, or var with one FMU). Continuous Reals are interpolated linearly; discrete Reals, Integers
    /// and Booleans held; both ends held. Set at every communication point, before the step from it.
    #[arg(long, value_name = "FILE.csv")]
    input: Option<PathBuf>,
    /// Variables to record, comma separated component.var, each possibly a pattern (`body.force[*]`;
    /// default: every output).
    #[arg(long, value_delimiter = ',')]
    outputs: Option<Vec<String>>,
    /// The result CSV, written as the run goes (via <csv>.partial, renamed once the run has succeeded; a symlink
    /// is followed; `-`: standard output).
    #[arg(long, default_value = "results.csv")]
    csv: PathBuf,
    /// Write each whole FMI 3.0 array recorded as one column whose cells hold its elements separated by spaces
    /// (row-major), as the Reference FMUs' CSV files and --input have them (default: a column per element, u[1],
    /// u[2], ...).
    #[arg(long)]
    array_columns: bool,
    /// Record every k-th communication point (the first and the last are always recorded).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    output_interval: u64,
    /// Print every log message of the FMUs.
    #[arg(long)]
    log: bool,
    /// Components to run as model exchange (comma separated names or patterns): cablesim integrates their
    /// states together with its own variable-step solver, locating their events; the others co-simulate.
    #[arg(long = "model-exchange", value_name = "COMPONENTS", value_delimiter = ',')]
    model_exchange: Vec<String>,
    /// Name components after their FMU's modelIdentifier instead of their file.
    #[arg(long)]
    identifier_names: bool,
    /// When a component discards a step (it cannot take it), hold it at its last successful time and go on with
    /// the others, and exit 0 (by default the run ends there, its rows are kept as <stem>.incomplete.csv and the
    /// exit status is 1). A component that asks to end the simulation ends the run normally either way.
    #[arg(long)]
    allow_discard: bool,
    /// Record outputs that are NaN or infinite and go on (by default the first such value ends the run with an
    /// error naming the variable and the time, its earlier rows kept as <stem>.incomplete.csv, exit status 1).
    #[arg(long)]
    allow_nonfinite: bool,
    /// Also record a row just before and just after each event of the model-exchange components, at the event's
    /// time (as fmpy's record_events); the communication points are recorded as always.
    #[arg(long)]
    event_rows: bool,
    /// Load a shared library with RTLD_GLOBAL first (e.g. libpython3.11.so for pythonfmu FMUs).
    #[arg(long, value_name = "LIB")]
    preload: Vec<PathBuf>,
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
        .map_err(|e| Error::option("--preload", &lib.display().to_string(), e.to_string()))?;
        std::mem::forget(l);
    }
    Ok(())
}

/// The command line's run options as the library takes them.
fn run_options(args: &RunArgs) -> Result<RunOptions> {
    Ok(RunOptions {
        stop: args.stop,
        schedule: match (args.jacobi, args.sampled) {
            (true, _) => Schedule::Jacobi,
            (_, true) => Schedule::Sampled,
            _ => Schedule::GaussSeidel,
        },
        input: args.input.as_deref().map(cablesim::input::InputTable::read).transpose()?,
        outputs: args.outputs.clone(),
        output_interval: args.output_interval,
        log_all: args.log,
        model_exchange: args.model_exchange.clone(),
        identifier_names: args.identifier_names,
        on_discard: if args.allow_discard { OnDiscard::HoldComponent } else { OnDiscard::EndRun },
        allow_nonfinite: args.allow_nonfinite,
        event_rows: args.event_rows,
        option_names: cablesim::run::CLI_NAMES,
        ..args.system.run_options()
    })
}

/// Prints discards and, on a terminal, a progress bar once a run takes over a second.
struct Reporter {
    began: Instant,
    last_draw: Instant,
    terminal: bool,
    drawn: bool,
}

impl Reporter {
    fn new() -> Reporter {
        let now = Instant::now();
        Reporter { began: now, last_draw: now, terminal: std::io::stderr().is_terminal(), drawn: false }
    }

    fn event(&mut self, event: &Event) {
        match event {
            Event::Discarded(d) => eprintln!("{}cablesim: {d}", if self.drawn { "\n" } else { "" }),
            Event::Ended(e) => eprintln!("{}cablesim: {e}", if self.drawn { "\n" } else { "" }),
            Event::Unrecorded(names) => {
                eprintln!("cablesim: not recorded (Clocks have no value between their ticks): {}", names.join(", "))
            }
            Event::EndsEarly { at, stop } => {
                eprintln!("cablesim: stopping at t = {at}: not every FMU can take the shorter last step to {stop}")
            }
            Event::Progress { time, fraction } => {
                if self.terminal
                    && self.began.elapsed().as_secs_f64() > 1.0
                    && self.last_draw.elapsed().as_millis() >= 100
                {
                    self.last_draw = Instant::now();
                    let bar = ((fraction * 30.0) as usize).min(30);
                    eprint!(
                        "\r[{}{}] {:5.1}%  t = {time:.3} s",
                        "#".repeat(bar),
                        " ".repeat(30 - bar),
                        fraction * 100.0
                    );
                    self.drawn = true;
                }
            }
        }
    }

    fn finish(&self) {
        if self.drawn {
            eprintln!("\r[{}] 100.0%", "#".repeat(30));
        }
    }
}

fn run(args: RunArgs) -> Result<()> {
    preload(&args.preload)?;
    let (mut system, _ssp) = run_options(&args)?.system(&mut |note| eprintln!("cablesim: {note}"))?;
    let mut columns = system.recorded_names()?.len() + 1;
    // Rows stream to <csv>.partial, which becomes <csv> only once the run has succeeded. A run that an FMU
    // ends with an error or a discard keeps its rows as <stem>.incomplete.csv; an interrupted one keeps nothing.
    let mut csv = CsvWriter::create(&args.csv)?;
    if args.array_columns {
        let arrays = system.recorded_arrays()?;
        columns -= arrays.iter().map(|a| a.len - 1).sum::<usize>();
        csv.join_arrays(arrays);
    }
    let mut reporter = Reporter::new();
    let outcome = system.run(&mut csv, &mut |e| reporter.event(e));
    reporter.finish();
    let kept = args.csv.with_extension("incomplete.csv");
    let keep = |csv: CsvWriter, e: Error| match csv.keep_incomplete(&kept) {
        Ok(rows) if rows > 0 => e.within(format!(
            "the {rows} rows recorded before it are in {} (its last row is the last good time)",
            kept.display()
        )),
        _ => e,
    };
    let report = match outcome {
        Err(e) if e.is_interrupted() => return Err(e),
        Err(e) => return Err(keep(csv, e)),
        Ok(report) => report,
    };
    if let (Some(d), false) = (report.discarded.first(), args.allow_discard) {
        return Err(keep(
            csv,
            Error::Invalid(format!(
                "{d}: the run ended at t = {} (--allow-discard holds it there and goes on with the others)",
                report.end_time
            )),
        ));
    }
    let to_stdout = csv.is_stdout();
    let rows = csv.finish()?;
    if to_stdout {
        // The rows are standard output: the summary goes beside them.
        eprintln!("cablesim: wrote {rows} rows, {columns} columns to standard output");
    } else {
        println!("wrote {} ({rows} rows, {columns} columns)", args.csv.display());
    }
    Ok(())
}

fn linearize(args: LinearizeArgs) -> Result<()> {
    let run = args.system.run_options();
    let options = cablesim::linear::LinearizeOptions {
        at: args.at,
        inputs: args.inputs_of,
        outputs: args.outputs,
        sampled: args.sampled,
    };
    let l = cablesim::linear::linearize(&run, &options, &mut |note| eprintln!("cablesim: {note}"))?;
    let bode = cablesim::linear::output::bode_pair(&l, args.bode.as_deref())?;
    print!("{}", cablesim::linear::output::summary(&l));
    for path in cablesim::linear::output::write(&l, &args.out, bode)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `--resolved`: the spec with what it includes merged in, the system's path absolute.
fn print_resolved(args: &SweepArgs) -> Result<()> {
    let mut spec = cablesim::study::spec::StudySpec::from_file(&args.spec)?;
    if let Some(s) = &args.system {
        spec.system = Some(s.clone());
    }
    print!("{}", spec.to_toml()?);
    Ok(())
}

/// Prints how many of `total` runs are done, on a terminal, at most five times a second.
fn runs_progress(total: u64) -> impl Fn(u64) + Sync {
    let began = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let last = std::sync::Mutex::new(began);
    move |done: u64| {
        let Ok(mut last) = last.lock() else { return };
        if terminal && (last.elapsed().as_millis() >= 200 || done == total) {
            *last = Instant::now();
            let rate = done as f64 / began.elapsed().as_secs_f64().max(1e-9);
            let eta = (total - done) as f64 / rate.max(1e-9);
            eprint!("\r{done}/{total} runs, {rate:.0} runs/s, ETA {eta:.0} s   ");
            if done == total {
                eprintln!();
            }
        }
    }
}

/// The error a study ends with when runs failed or were discarded (unless that is allowed).
fn failures(rows: &[cablesim::study::RunRow], allowed: bool) -> Result<()> {
    let failed = |r: &&cablesim::study::RunRow| matches!(r.status, RunStatus::Failed | RunStatus::Discarded);
    match rows.iter().find(failed) {
        Some(first) if !allowed => Err(Error::Invalid(format!(
            "{} of {} runs failed or were discarded (the first, run {}: {}); their rows say why (--allow-failures exits 0)",
            rows.iter().filter(failed).count(),
            rows.len(),
            first.index,
            first.reason
        ))),
        _ => Ok(()),
    }
}

/// Runs a study; `Ok(false)` when it was interrupted (the finished runs are written).
fn sweep(args: SweepArgs) -> Result<bool> {
    preload(&args.preload)?;
    if args.resolved {
        return print_resolved(&args).map(|_| true);
    }
    let plan = Plan::from_file(&args.spec, args.system.as_deref())?;
    if args.dry_run {
        println!("{{\"runs\": {}}}", plan.runs());
        return Ok(true);
    }
    let out = args.out.clone().expect("clap requires --out without --dry-run");
    let range = match &args.runs {
        Some(text) => parse_range(text, plan.runs())?,
        None => 0..plan.runs(),
    };
    prepare_out(&out, &args.spec, args.force)?;
    // Ctrl-C or SIGTERM (caught since main): no new runs start; the finished ones are written as usual.
    let (total, began) = (range.end - range.start, Instant::now());
    let rows = plan.execute(range, args.threads, &runs_progress(total))?;
    let interrupted = cablesim::interrupt::is_set();
    write_runs(&out.join("runs.csv"), &plan, &rows)?;
    let plots = if args.no_plots { vec![] } else { write_plots(&out, &plan, &rows, interrupted)? };
    // The summary last: it lists the plots, and its presence says the folder is whole.
    let written: Vec<PathBuf> = plots.iter().map(|p| p.path.clone()).collect();
    write_summary(&out.join("summary.json"), &plan, &rows, interrupted, &written)?;
    let seconds = began.elapsed().as_secs_f64();
    let (runs, rate, passing) =
        (rows.len(), rows.len() as f64 / seconds.max(1e-9), rows.iter().filter(|r| r.passes).count());
    println!("{runs} runs in {seconds:.1} s ({rate:.0} runs/s): {}; {passing} pass", status_counts(&rows));
    println!("wrote {} and {}", out.join("runs.csv").display(), out.join("summary.json").display());
    for p in plots {
        println!("wrote {}", p.path.display());
    }
    if interrupted {
        eprintln!("cablesim: interrupted: {runs} of {total} runs finished and written");
        return Ok(false);
    }
    failures(&rows, args.allow_failures).map(|_| true)
}

fn info(args: InfoArgs) -> Result<()> {
    for path in &args.inputs {
        let (components, system) = listings(path)?;
        print!("{}", table(&components));
        if let Some(system) = system {
            print!("{}", system_table(&system));
        }
    }
    Ok(())
}

fn cross_check(args: CrossCheckArgs) -> Result<()> {
    preload(&args.preload)?;
    let imported = cablesim::cross_check::import(&args.vendor, &args.out, env!("CARGO_PKG_VERSION"))?;
    if imported.is_empty() {
        return Err(Error::Invalid(format!("{}: no FMU in the cross-check layout under fmus/", args.vendor.display())));
    }
    let passed = imported.iter().filter(|i| i.problem.is_none()).count();
    for i in &imported {
        let worst = i
            .worst
            .as_ref()
            .map(|w| match w.size {
                0.0 => " (equal to the reference)".to_owned(),
                size => format!(" (largest deviation: {} by {size:.3e} at t = {} s)", w.variable, w.time),
            })
            .unwrap_or_default();
        match &i.problem {
            None => println!("passed  {}{worst}", i.results.display()),
            Some(p) => println!("FAILED  {}: {p}{worst}", i.results.display()),
        }
    }
    println!("{passed} of {} passed", imported.len());
    if passed < imported.len() && !args.allow_failures {
        return Err(Error::Invalid(format!(
            "{} of {} did not pass (their ReadMe.txt says why; --allow-failures exits 0 all the same)",
            imported.len() - passed,
            imported.len()
        )));
    }
    Ok(())
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, which makes a print to a closed pipe (`cablesim linearize ... | head`) panic; the
    // default ends the process quietly, as every Unix tool does.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    fmi_import::archive::set_limits(fmi_import::archive::Limits {
        max_unpacked: cli.max_unpacked,
        max_entries: cli.max_entries,
    });
    fmi_import::cache::configure(fmi_import::cache::from_settings(
        cli.cache.as_deref().map(Path::as_os_str),
        cli.cache_size,
    ));
    // Ctrl-C and SIGTERM become an error that unwinds: temporary folders and partial CSVs are removed.
    cablesim::interrupt::install();
    let result = match cli.command {
        Command::Run(a) => run(a),
        Command::Info(a) => info(a),
        Command::CrossCheck(a) => cross_check(a),
        Command::Linearize(a) => linearize(a),
        Command::Sweep(a) => match sweep(a) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(130),
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is_interrupted() || cablesim::interrupt::is_set() => {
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
