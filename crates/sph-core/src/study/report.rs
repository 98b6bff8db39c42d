//! `study.csv` (one row per run) and `study.md` (the same table, the convergence orders and the
//! Pareto front) of a finished study.

use super::pareto;
use super::run::Study;
use std::fmt::Write;

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6e}")
    } else {
        String::new()
    }
}

fn short(v: f64) -> String {
    if !v.is_finite() {
        "–".into()
    } else if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e4) {
        format!("{v:.2e}")
    } else {
        format!("{v:.3}")
    }
}

/// The machine, from /proc/cpuinfo (Linux): "N-core MODEL".
pub fn machine() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(str::trim).unwrap_or("unknown CPU");
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!("{cores}-core {model}")
}

impl Study {
    /// Indices of the runs on the Pareto front of (CPU seconds, error).
    pub fn pareto(&self) -> Vec<usize> {
        let c: Vec<f64> = self.rows.iter().map(|r| r.cost()).collect();
        let e: Vec<f64> = self.rows.iter().map(|r| if r.score() > 0.0 { r.score() } else { f64::NAN }).collect();
        pareto::front(&c, &e)
    }

    /// `study.csv`.
    pub fn csv(&self) -> String {
        let front = self.pareto();
        let mut s = String::from("run,");
        for a in &self.axes {
            s += &a.key;
            s.push(',');
        }
        s += "dx,particles,fluid_particles,steps,sim_time,wall_seconds,cpu_seconds,particle_steps_per_second,peak_rss_mb,error,richardson_error,pareto,status\n";
        for (i, r) in self.rows.iter().enumerate() {
            let _ = write!(s, "{},", i + 1);
            for (_, v) in &r.settings {
                let _ = write!(s, "{},", v.replace(',', ";").replace('"', ""));
            }
            let _ = writeln!(
                s,
                "{},{},{},{},{},{:.3},{:.3},{:.4e},{:.1},{},{},{},{}",
                num(r.dx),
                r.particles,
                r.fluid,
                r.steps,
                num(r.time),
                r.wall_seconds,
                r.cpu_seconds,
                r.particle_steps_per_second,
                r.peak_rss_bytes as f64 / 1048576.0,
                num(r.error),
                num(r.richardson_error),
                front.contains(&i),
                r.status.replace(',', ";")
            );
        }
        s
    }

    /// `study.md`.
    pub fn markdown(&self, title: &str) -> String {
        let front = self.pareto();
        let mut s = format!("# {title}\n\n");
        let _ = writeln!(s, "Scene `{}`; metric **{}**: {}.", self.scene.display(), self.metric.name(), self.metric.definition());
        if !self.base.is_empty() {
            let _ = writeln!(s, "Every run also sets `{}`.", self.base.join("`, `"));
        }
        let _ = writeln!(
            s,
            "\nMachine: {} ({} run(s) at a time). CPU seconds are the process's CPU time during stepping (all threads); \
             wall seconds and throughput are on a machine shared with other work, so read them as ±30%. \
             Peak memory is the process's peak resident set during the run.\n",
            machine(),
            self.jobs
        );
        s += "| # |";
        for a in &self.axes {
            let _ = write!(s, " {} |", a.key);
        }
        s += " particles | steps | wall s | CPU s | particle-steps/s | peak MB | error | Richardson error | status |\n|---|";
        s += &"---|".repeat(self.axes.len() + 9);
        s.push('\n');
        for (i, r) in self.rows.iter().enumerate() {
            let mark = if front.contains(&i) { " ★" } else { "" };
            let _ = write!(s, "| {}{mark} |", i + 1);
            for (_, v) in &r.settings {
                let _ = write!(s, " {} |", v.replace('"', ""));
            }
            let _ = writeln!(
                s,
                " {} | {} | {:.1} | {:.1} | {:.2e} | {:.0} | {} | {} | {} |",
                r.particles,
                r.steps,
                r.wall_seconds,
                r.cpu_seconds,
                r.particle_steps_per_second,
                r.peak_rss_bytes as f64 / 1048576.0,
                short(r.error),
                short(r.richardson_error),
                r.status
            );
        }
        s += "\n★: on the Pareto front of (CPU seconds, error): no other run is both cheaper and more accurate";
        s += if self.metric.is_relative() { " (error: the Richardson error where known).\n" } else { ".\n" };
        if self.orders.iter().any(|o| o.dx.len() >= 2) {
            s += "\n## Convergence with dx\n\n| other settings | dx | fitted order of the error | observed order p (three finest) |\n|---|---|---|---|\n";
            for o in self.orders.iter().filter(|o| o.dx.len() >= 2) {
                let dx: Vec<String> = o.dx.iter().map(|d| format!("{d:.3e}")).collect();
                let g = if o.group.is_empty() { "–".to_string() } else { o.group.replace('"', "") };
                let _ = writeln!(s, "| {g} | {} | {} | {} |", dx.join(", "), o.fitted.map(|p| format!("{p:.2}")).unwrap_or("–".into()), o.observed.map(|p| format!("{p:.2}")).unwrap_or("–".into()));
            }
            s += "\nFitted order: least-squares slope of ln error against ln dx";
            if self.metric.is_relative() {
                s += " (the error against the Richardson-extrapolated solution)";
            }
            s += ". Observed order p = ln(‖q₁-q₂‖/‖q₂-q₃‖)/ln r of the metric's sampled series from the three finest runs \
                  (Roache 1998 §5.4); \"–\" when the differences do not shrink.\n";
        }
        if !front.is_empty() {
            s += "\n## Best per unit of cost (the Pareto front, cheapest first)\n\n";
            for &i in &front {
                let r = &self.rows[i];
                let set: Vec<String> = r.settings.iter().map(|(k, v)| format!("{k}={}", v.replace('"', ""))).collect();
                let _ = writeln!(s, "- run {}: `{}`: error {} for {:.1} CPU s", i + 1, set.join(" "), short(r.score()), r.cpu_seconds);
            }
        }
        s
    }
}
