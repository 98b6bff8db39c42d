//! `sph study` end to end: a tiny self-convergence study writes study.csv (one row per run, every
//! column filled), study.md and a PNG; bad arguments exit with code 2 before any run and write nothing.

use std::path::PathBuf;
use std::process::Command;

const TANK: &str = r#"[simulation]
dimension = 2
dx = 0.02
end_time = 0.03
gravity = [0.0, -9.81]

[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.2, 0.2] }

[[boundary]]
box = { min = [0.0, 0.0], max = [0.4, 0.4] }
open = ["top"]
"#;

fn setup(name: &str) -> (PathBuf, String) {
    let d = std::env::temp_dir().join(format!("sph-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let scene = d.join("tank.toml");
    std::fs::write(&scene, TANK).unwrap();
    (d, scene.display().to_string())
}

fn sph(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sph")).args(args).output().expect("run sph");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn study_writes_table_markdown_and_plot() {
    let (dir, scene) = setup("ok");
    let out = dir.join("study");
    let o = out.to_str().unwrap();
    let (code, err) = sph(&[
        "study", &scene, "--vary", "simulation.dx=0.04,0.02,0.01", "--vary", "simulation.cfl=0.2,0.3", "--metric", "self", "--out", o, "--threads", "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("[6/6]"), "progress is shown per run: {err}");
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "header + one row per combination:\n{csv}");
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in ["simulation.dx", "simulation.cfl", "particles", "steps", "wall_seconds", "particle_steps_per_second", "peak_rss_mb", "error"] {
        assert!(header.contains(&col), "column {col} missing: {}", lines[0]);
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (pc, ec, sc) = (col("particles"), col("error"), col("steps"));
    for row in &lines[1..] {
        let f: Vec<&str> = row.split(',').collect();
        assert!(f.last().unwrap().contains("completed"), "{row}");
        assert!(f[pc].parse::<usize>().unwrap() > 0 && f[sc].parse::<u64>().unwrap() > 0, "{row}");
        assert!(f[ec].parse::<f64>().unwrap() >= 0.0, "{row}");
    }
    // Finer runs have more particles; the finest run of each cfl is the self reference (error 0).
    let parts: Vec<usize> = lines[1..].iter().map(|r| r.split(',').nth(pc).unwrap().parse().unwrap()).collect();
    assert!(parts[0] < parts[2] && parts[2] < parts[4], "{parts:?}");
    assert_eq!(lines[5].split(',').nth(ec).unwrap().parse::<f64>().unwrap(), 0.0);
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(md.contains("| # |") && md.contains("Convergence with dx") && md.contains("Pareto"), "{md}");
    let png = std::fs::read(out.join("study.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_arguments_exit_2_and_write_nothing() {
    let (dir, scene) = setup("bad");
    let out = dir.join("study");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--vary", "simulation.dx"], "KEY=V1,V2"),
        (&["--vary", "simulation.dx=0.04,,0.02"], "empty value"),
        (&["--vary", "simulation.speed=1,2"], "speed"),
        (&["--vary", "simulation.dx=0.04,fast"], "simulation.dx"),
        (&["--vary", "simulation.dx=0.04,0.02", "--vary", "simulation.dx=0.01"], "twice"),
        (&["--vary", "simulation.dx=0.04,0.02", "--metric", "accuracy"], "unknown metric"),
        (&["--vary", "simulation.dx=0.04,0.02", "--metric", "reference"], "--reference"),
        (&["--vary", "simulation.cfl=0.1,0.2", "--metric", "self"], "simulation.dx"),
        (&["--vary", "simulation.dx=0.04,0.02", "--jobs", "0"], "--jobs"),
    ];
    for (k, (args, needle)) in cases.iter().enumerate() {
        let mut a = vec!["study", scene.as_str(), "--out", o];
        a.extend_from_slice(args);
        let (code, err) = sph(&a);
        assert_eq!(code, 2, "case {k} {args:?}: exit {code}: {err}");
        assert!(err.contains(needle), "case {k}: message lacks `{needle}`: {err}");
        assert!(!err.contains("panicked"), "case {k}: {err}");
        assert!(!out.exists(), "case {k}: output written for bad arguments");
    }
}
