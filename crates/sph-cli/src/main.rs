//! `sph`: run, check and render SPH scenes.
//!
//! Exit codes: 0 success, 2 bad scene or arguments, 3 the run went unstable (frames so far are
//! kept), 130 interrupted by SIGINT/SIGTERM (the current state is written as a last frame and
//! checkpointed), 1 any other failure (e.g. output not writable). `sph run SCENE --resume DIR`
//! continues from DIR/checkpoint.h5 (a checkpoint of another scene or format: exit 2).

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::render::{self, Field};
use sph_core::{Error, Kind, Output, Simulation};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// `println!` that ends the program quietly when stdout is closed (`sph check … | head`): Rust
/// ignores SIGPIPE, and `println!` would panic on the broken pipe.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if writeln!(std::io::stdout(), $($arg)*).is_err() {
            std::process::exit(0);
        }
    }};
}

mod study;

/// Weakly compressible SPH after Monaghan: run TOML scenes, check them, and render their output.
#[derive(Parser)]
#[command(name = "sph", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write particles.h5, particles.xdmf, diagnostics.csv, probes.csv and run.json.
    Run {
        /// Scene file (TOML; see docs/scenes.md).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scene key, e.g. --set simulation.end_time=0.5 or --set fluid[0].viscosity=1e-6.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Worker threads [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Continue the run in DIR (its output directory) from DIR/checkpoint.h5: frames and CSV
        /// rows are appended after the checkpoint's; SCENE (with --set) must be the scene that wrote
        /// it, except simulation.end_time, max_steps and checkpoint_interval.
        #[arg(long, value_name = "DIR")]
        resume: Option<PathBuf>,
    },
    /// Build a scene and print particle counts, h, c0, the first dt and the enabled physics; do not run.
    Check {
        /// Scene file.
        scene: PathBuf,
        /// Override a scene key (as for `run`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Run a scene once per combination of varied keys and write study.csv, study.md and study.png
    /// (error against CPU cost, Pareto front marked), with the observed order of convergence in dx.
    Study {
        /// Scene file.
        scene: PathBuf,
        /// A key and its values, e.g. --vary simulation.dx=0.01,0.005 (repeatable: all combinations
        /// run). The value `none` removes the key, e.g. --vary simulation.density_diffusion=none,...
        #[arg(long, value_name = "KEY=V1,V2,...", required = true)]
        vary: Vec<String>,
        /// Error measure: reference, poiseuille, taylor_green, hydrostatic or self [default:
        /// reference with --reference, else the analytic solution the scene file is named after, else self].
        #[arg(long)]
        metric: Option<String>,
        /// Reference CSV (`time,<quantity>` header, SI units) for --metric reference.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Quantity for --metric self: kinetic_energy (default), front, max_speed or probe_pressure (at the first probe).
        #[arg(long)]
        quantity: Option<String>,
        /// Override a scene key in every run (as for `run`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output directory [default: out/study-<scene file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Runs at the same time [default: 1, sequential].
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Worker threads per run [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Title of study.md [default: "Study: <scene file stem>"].
        #[arg(long)]
        title: Option<String>,
    },
    /// Convert a run's frames (particles.h5) to VTU (+ frames.pvd), VTKHDF, PLY or CSV, one file per
    /// frame with every per-particle field, in OUTDIR/export/<format>/frame_NNNNNN.<ext>.
    Export {
        /// Output directory of a run (holds particles.h5).
        outdir: PathBuf,
        /// vtu, vtkhdf, ply or csv.
        #[arg(long)]
        format: String,
        /// Frame index to export [default: the last frame].
        #[arg(long, conflicts_with = "all")]
        frame: Option<usize>,
        /// Export every frame.
        #[arg(long)]
        all: bool,
        /// Directory to write to [default: OUTDIR/export/<format>].
        #[arg(long)]
        dest: Option<PathBuf>,
    },
    /// Write PNG pictures of a run's particles coloured by a field, with a colour bar.
    Render {
        /// Output directory of a run (holds particles.h5).
        outdir: PathBuf,
        /// Frame index to draw [default: the last frame].
        #[arg(long, conflicts_with = "all")]
        frame: Option<usize>,
        /// Draw every frame.
        #[arg(long)]
        all: bool,
        /// Colour by: speed, pressure, density or material.
        #[arg(long, default_value = "speed")]
        field: String,
        /// Picture width in pixels.
        #[arg(long, default_value_t = 1000)]
        width: usize,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { scene, out, set, threads, quiet, resume } => run(&scene, out, &set, threads, quiet, resume),
        Command::Check { scene, set } => check(&scene, &set),
        Command::Render { outdir, frame, all, field, width } => render_cmd(&outdir, frame, all, &field, width),
        Command::Export { outdir, format, frame, all, dest } => export_cmd(&outdir, &format, frame, all, dest),
        Command::Study { scene, vary, metric, reference, quantity, set, out, jobs, threads, title } => {
            study::run(study::Args { scene, vary, metric, reference, quantity, set, out, jobs, threads, title })
        }
    }
}

fn load(scene: &Path, set: &[String]) -> Result<Simulation, ExitCode> {
    Simulation::from_toml_file(scene, set).map_err(|e| {
        // A rejected value that came from `--set` names the override, not a line of the file.
        let e = sph_core::scene::blame_override(e, set);
        eprintln!("error: {e}");
        ExitCode::from(2)
    })
}

fn check(scene: &Path, set: &[String]) -> ExitCode {
    let sim = match load(scene, set) {
        Ok(s) => s,
        Err(c) => return c,
    };
    out!("scene: {}", scene.display());
    out!("dimension: {}", sim.dimension());
    out!(
        "particles: {} ({} fluid, {} boundary force, {} wall, {} body)",
        sim.n_particles(),
        sim.count(Kind::Fluid),
        sim.count(Kind::Boundary),
        sim.count(Kind::Wall),
        sim.count(Kind::Body) + sim.count(Kind::Solid)
    );
    if let Some(sk) = sim.skin() {
        out!(
            "skin: {} particles, {} springs between them and {} anchors to the bodies, k = {:.4e} N/m, mass {:.4e} kg (taken from the bodies)",
            sk.particles,
            sk.links,
            sk.anchors,
            sk.stiffness,
            sk.mass
        );
    }
    for b in sim.bodies() {
        out!(
            "body {}: {}, mass {:.6e} kg, centre of mass {:?} m",
            b.name,
            b.motion,
            b.mass,
            &b.position[..sim.dimension()]
        );
    }
    sph_core::with_world!(&sim.world, |w| {
        let p = &w.physics;
        out!("h: {:.6e} m (dx {:.6e} m, h/dx {})", p.h, sim.scene.simulation.dx, sim.scene.simulation.h_over_dx);
        for m in &p.materials {
            out!("fluid {}: rho0 {} kg/m3, c0 {:.4} m/s, nu {:e} m2/s", m.name, m.eos.rho0, m.eos.c0, m.nu);
        }
        let (dt, limit) = w.next_dt();
        let sc = &sim.scene.simulation;
        let cfl = match (sc.scheme, &sc.dfsph) {
            (sph_core::scene::SchemeKind::Dfsph, d) => format!("simulation.dfsph.cfl {}", d.clone().unwrap_or_default().cfl),
            _ => format!("cfl {}{}", w.settings.cfl, if sc.cfl.is_some() { "" } else { ", the default" }),
        };
        out!("first dt: {dt:.6e} s ({limit:?} limit; {cfl})");
        out!("end time: {} s, output every {} s", sim.end_time(), sim.output_interval);
    });
    out!("kernel: {}", sim.scene.simulation.kernel.name());
    out!("pipeline:");
    for line in sim.pipeline() {
        out!("  {line}");
    }
    ExitCode::SUCCESS
}

/// Build rayon's global pool with `threads` workers (default: `RAYON_NUM_THREADS` or all cores);
/// false when `threads` is 0
/// or the pool exists already. With `join`, the calling thread is worker 0 of the pool
/// (`use_current_thread`): the step loop then runs inside the pool, so every parallel loop of a
/// step is entered from a worker (no hand-off to another thread and wait on a latch per loop), and
/// on 1 thread the run is sequential on the calling thread with no other thread at all. `join` must
/// be false when other threads (study jobs) will submit work while this one waits for them: this
/// thread does not take work it did not submit.
pub(crate) fn global_pool(threads: Option<usize>, join: bool) -> bool {
    if threads == Some(0) {
        return false;
    }
    let mut b = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0));
    if join {
        b = b.use_current_thread();
    }
    b.build_global().is_ok()
}

fn run(scene: &Path, out: Option<PathBuf>, set: &[String], threads: Option<usize>, quiet: bool, resume: Option<PathBuf>) -> ExitCode {
    if !global_pool(threads, true) {
        eprintln!("error: --threads must be a positive number");
        return ExitCode::from(2);
    }
    let stop = match stop_flag() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: cannot install the SIGINT/SIGTERM handler: {e}");
            return ExitCode::from(1);
        }
    };
    let mut sim = match load(scene, set) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let stem = scene.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "run".into());
    if let (Some(r), Some(o)) = (&resume, &out) {
        if r != o {
            eprintln!("error: --out {} and --resume {}: a resumed run writes into the directory it resumes", o.display(), r.display());
            return ExitCode::from(2);
        }
    }
    let dir = resume.clone().or(out).unwrap_or_else(|| PathBuf::from("out").join(stem));
    let opened = match &resume {
        Some(d) => sim.resume(d).map_err(|e| match e {
            Error::Scene(e) => {
                eprintln!("error: cannot resume: {e}");
                ExitCode::from(2)
            }
            e => {
                eprintln!("error: cannot resume from {}: {e}", d.display());
                ExitCode::from(1)
            }
        }),
        None => Output::create(&dir, &sim).map_err(|e| {
            eprintln!("error: cannot create output in {}: {e}", dir.display());
            ExitCode::from(1)
        }),
    };
    let mut output = match opened {
        Ok(o) => o,
        Err(c) => return c,
    };
    if resume.is_some() {
        let path = dir.join(sph_core::io::checkpoint::FILE);
        let status = sph_core::io::checkpoint::read_header(&path).map(|h| h.status).unwrap_or_default();
        if status == "unstable" {
            eprintln!("WARNING: {} was written when the guard stopped the run: the same scene will go unstable again", path.display());
        }
        if !quiet {
            eprintln!("resuming at t = {} s (step {}, {} frames kept) from {} ({status})", sim.time(), sim.steps(), output.frames(), path.display());
        }
    }
    let n = sim.n_particles();
    let end = sim.end_time();
    if !quiet {
        eprintln!("running {} ({} particles, {} fluid) to t = {end} s → {}", scene.display(), n, sim.count(Kind::Fluid), dir.display());
    }
    let tty = std::io::stderr().is_terminal() && !quiet;
    let bar = tty.then(|| {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]").expect("template"),
        );
        b
    });
    let start = Instant::now();
    let mut last_line = Instant::now();
    let steps0 = sim.steps();
    let mut on_step = |p: &sph_core::Progress| {
        let wall = start.elapsed().as_secs_f64().max(1e-9);
        let rate = (p.steps - steps0) as f64 * p.particles as f64 / wall;
        if let Some(b) = &bar {
            b.set_position((1000.0 * p.time / p.end_time).min(1000.0) as u64);
            b.set_message(format!("{:.4} s, step {}, dt {:.2e} s, {:.2} M particle-steps/s", p.time, p.steps, p.dt, rate / 1e6));
        } else if !quiet && last_line.elapsed().as_secs_f64() > 5.0 {
            last_line = Instant::now();
            let eta = wall * (p.end_time - p.time) / p.time.max(1e-12);
            eprintln!("t = {:.4} s / {} s, step {}, dt {:.2e} s, {:.2} M particle-steps/s, ETA {:.0} s", p.time, p.end_time, p.steps, p.dt, rate / 1e6, eta);
        }
        !stop.load(Ordering::Relaxed)
    };
    let result = sim.run(None, Some(&mut output), &mut on_step);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // Accuracy warnings (also in run.json): printed even with --quiet.
    for w in sim.warnings() {
        eprintln!("WARNING: {w}");
    }
    match result {
        Ok(s) => {
            if !quiet {
                eprintln!(
                    "done: {} steps, t = {:.4} s, {:.1} s wall, {:.2} M particle-steps/s, {} frames in {}",
                    s.steps,
                    s.time,
                    s.wall_seconds,
                    s.particle_steps_per_second / 1e6,
                    s.frames,
                    dir.display()
                );
            }
            ExitCode::SUCCESS
        }
        Err(Error::Interrupted) => match sim.write_checkpoint(&output, "interrupted").and_then(|_| finish_interrupted(&sim, &mut output)) {
            Ok(()) => {
                eprintln!(
                    "interrupted at t = {:.6} s (step {}): the state is written as frame {}; {} frames and run.json (status \"interrupted\") in {}",
                    sim.time(),
                    sim.steps(),
                    output.frames().saturating_sub(1),
                    output.frames(),
                    dir.display()
                );
                ExitCode::from(130)
            }
            Err(e) => {
                eprintln!("error: interrupted, and the last frame could not be written: {e}");
                ExitCode::from(1)
            }
        },
        Err(Error::Unstable(e)) => {
            eprintln!("error: {e}\n{} frames written so far are kept in {}", output.frames(), dir.display());
            ExitCode::from(3)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// A flag raised by SIGINT or SIGTERM; the run loop polls it between steps. A second signal while
/// the flag is up ends the process at once with code 130.
fn stop_flag() -> std::io::Result<Arc<AtomicBool>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag))?;
        signal_hook::flag::register(sig, Arc::clone(&flag))?;
    }
    Ok(flag)
}

/// After an interrupt: write the current state as a last frame (unless it was just written) and
/// bring run.json's frame count up to date (the core wrote it with status "interrupted").
fn finish_interrupted(sim: &Simulation, output: &mut Output) -> Result<(), Error> {
    if output.last_time().is_some_and(|t| t >= sim.time()) {
        return Ok(());
    }
    output.write_frame(sim)?;
    let path = output.dir().join("run.json");
    let text = std::fs::read_to_string(&path)?;
    let mut run: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
    run["frames"] = serde_json::Value::from(output.frames());
    let text = serde_json::to_string_pretty(&run).map_err(|e| Error::Output(e.to_string()))?;
    std::fs::write(&path, text + "\n")?;
    Ok(())
}

/// Open a run's particles.h5 and pick the frames named by `--frame`/`--all` (default: the last).
fn open_frames(outdir: &Path, frame: Option<usize>, all: bool) -> Result<(sph_core::io::OutputReader, Vec<usize>), ExitCode> {
    let reader = sph_core::io::read_output(outdir).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    if reader.is_empty() {
        eprintln!("error: {} holds no frame", outdir.display());
        return Err(ExitCode::from(2));
    }
    let frames: Vec<usize> = if all {
        (0..reader.len()).collect()
    } else {
        let i = frame.unwrap_or(reader.len() - 1);
        if i >= reader.len() {
            eprintln!("error: --frame {i}: the run has frames 0..{}", reader.len() - 1);
            return Err(ExitCode::from(2));
        }
        vec![i]
    };
    Ok((reader, frames))
}

fn export_cmd(outdir: &Path, format: &str, frame: Option<usize>, all: bool, dest: Option<PathBuf>) -> ExitCode {
    let format: sph_core::io::export::Format = match format.parse() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: --format: {e}");
            return ExitCode::from(2);
        }
    };
    let (reader, frames) = match open_frames(outdir, frame, all) {
        Ok(r) => r,
        Err(c) => return c,
    };
    let dest = dest.unwrap_or_else(|| outdir.join("export").join(format.extension()));
    match sph_core::io::export::export(&reader, format, &frames, &dest) {
        Ok(paths) => {
            for p in paths {
                out!("{}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn render_cmd(outdir: &Path, frame: Option<usize>, all: bool, field: &str, width: usize) -> ExitCode {
    let field: Field = match field.parse() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: --field: {e}");
            return ExitCode::from(2);
        }
    };
    let (reader, frames) = match open_frames(outdir, frame, all) {
        Ok(r) => r,
        Err(c) => return c,
    };
    for i in frames {
        let path = outdir.join(format!("{}_{:06}.png", field.name(), i));
        match reader.frame(i).and_then(|f| render::render(&f, &field, &path, width)) {
            Ok(()) => out!("{}", path.display()),
            Err(e) => {
                eprintln!("error: frame {i}: {e}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}

