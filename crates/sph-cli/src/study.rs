//! `sph study`: argument checking, per-run progress lines, and the output files.

use sph_core::study::{self, Axis, Event, Metric, Plan};
use std::path::PathBuf;
use std::process::ExitCode;

/// The command's arguments.
#[allow(missing_docs)]
pub struct Args {
    pub scene: PathBuf,
    pub vary: Vec<String>,
    pub metric: Option<String>,
    pub reference: Option<PathBuf>,
    pub quantity: Option<String>,
    pub set: Vec<String>,
    pub out: Option<PathBuf>,
    pub jobs: usize,
    pub threads: Option<usize>,
    pub title: Option<String>,
}

fn bad(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

fn settings(s: &[(String, String)]) -> String {
    s.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
}

/// Run the study; exit 2 on bad arguments (before any run), 1 when output cannot be written, 3 when
/// every run failed.
pub fn run(a: Args) -> ExitCode {
    if a.jobs == 0 {
        return bad("--jobs must be at least 1");
    }
    if !crate::global_pool(a.threads, a.jobs == 1) {
        return bad("--threads must be a positive number");
    }
    let axes: Vec<Axis> = match a.vary.iter().map(|v| v.parse()).collect::<Result<_, String>>() {
        Ok(x) => x,
        Err(e) => return bad(e),
    };
    for (i, x) in axes.iter().enumerate() {
        if axes[..i].iter().any(|y| y.key == x.key) {
            return bad(format!("--vary {} is given twice", x.key));
        }
    }
    let name = a.metric.clone().unwrap_or_else(|| study::metric::default_name(&a.scene, a.reference.is_some()).to_string());
    let metric = match Metric::parse(&name, a.reference.as_deref(), a.quantity.as_deref()) {
        Ok(m) => m,
        Err(e) => return bad(format!("--metric: {e}")),
    };
    let plan = Plan { scene: a.scene.clone(), base: a.set.clone(), axes, metric, jobs: a.jobs };
    let total = match plan.check() {
        Ok(n) => n,
        Err(e) => return bad(e),
    };
    if plan.metric.is_relative() && !plan.axes.iter().any(|x| x.key == "simulation.dx" && x.values.len() >= 2) {
        return bad("--metric self needs --vary simulation.dx with at least two values (three for an observed order)");
    }
    let stem = a.scene.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "scene".into());
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("study-{stem}")));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return ExitCode::from(1);
    }
    eprintln!("study of {}: {total} runs, metric {}, {} at a time → {}", a.scene.display(), plan.metric.name(), a.jobs, dir.display());
    let on_event = |e: Event| match e {
        Event::Start { index, total, settings: s, particles } => eprintln!("[{}/{total}] {} ({particles} particles) ...", index + 1, settings(s)),
        Event::Done { index, total, row } => eprintln!(
            "[{}/{total}] {}: {}, {} steps, {:.1} s wall, {:.1} s CPU, error {:.4e}",
            index + 1,
            settings(&row.settings),
            row.status,
            row.steps,
            row.wall_seconds,
            row.cpu_seconds,
            row.error
        ),
    };
    let result = plan.run(&on_event);
    let title = a.title.clone().unwrap_or_else(|| format!("Study: {stem}"));
    let write = || -> Result<(), String> {
        std::fs::write(dir.join("study.csv"), result.csv()).map_err(|e| e.to_string())?;
        std::fs::write(dir.join("study.md"), result.markdown(&title)).map_err(|e| e.to_string())?;
        study::plot::write(&result, &dir.join("study.png")).map_err(|e| e.to_string())
    };
    if let Err(e) = write() {
        eprintln!("error: cannot write the study to {}: {e}", dir.display());
        return ExitCode::from(1);
    }
    for o in result.orders.iter().filter(|o| o.dx.len() >= 2) {
        eprintln!(
            "convergence {}: fitted order {}, observed order {}",
            if o.group.is_empty() { "(all)" } else { &o.group },
            o.fitted.map(|p| format!("{p:.2}")).unwrap_or("–".into()),
            o.observed.map(|p| format!("{p:.2}")).unwrap_or("–".into())
        );
    }
    out!("{}", dir.join("study.md").display());
    if result.rows.iter().all(|r| r.status != "completed") {
        eprintln!("error: every run failed");
        return ExitCode::from(3);
    }
    ExitCode::SUCCESS
}
