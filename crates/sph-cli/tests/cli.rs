//! The `sph` command end to end: a run writes every output file and renders; broken scenes exit
//! with code 2 and a message naming file, line and key, writing nothing; an unstable run exits with
//! code 3, names step, time and particle, and keeps the frames written so far.

use std::path::{Path, PathBuf};
use std::process::Command;

const GOOD: &str = r#"[simulation]
dimension = 2
dx = 0.02
end_time = 0.05
output_interval = 0.01
gravity = [0.0, -9.81]

[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.2, 0.2] }

[[boundary]]
box = { min = [0.0, 0.0], max = [0.4, 0.4] }
open = ["top"]

[[probe]]
position = [0.1, 0.05]
"#;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sph(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sph")).args(args).output().expect("run sph");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn run_writes_all_outputs_and_render_draws_them() {
    let dir = tmp("run");
    let scene = write(&dir, "tank.toml", GOOD);
    let out = dir.join("out");
    let (code, _, err) = sph(&["run", &scene, "--out", out.to_str().unwrap(), "--set", "simulation.end_time=0.03", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    for f in ["particles.h5", "particles.xdmf", "diagnostics.csv", "probes.csv", "run.json"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let diag = std::fs::read_to_string(out.join("diagnostics.csv")).unwrap();
    assert_eq!(diag.lines().count(), 1 + 4, "header + frames at t = 0, 0.01, 0.02, 0.03");
    let run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "completed");
    assert_eq!(run["threads"], 1);
    assert!(run["particle_steps_per_second"].as_f64().unwrap() > 0.0);
    let (code, stdout, err) = sph(&["render", out.to_str().unwrap(), "--all", "--field", "pressure"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.lines().count(), 4);
    let png = std::fs::read(out.join("pressure_000003.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let (code, stdout, _) = sph(&["check", &scene]);
    assert_eq!(code, 0);
    for needle in ["particles:", "first dt:", "scheme: wcsph", "continuity", "water ← boundary[0]: pressure", "gravity"] {
        assert!(stdout.contains(needle), "check output lacks {needle}:\n{stdout}");
    }
    assert!(!stdout.contains("viscosity:"), "a scene without viscosity lists no viscosity term:\n{stdout}");
}

#[test]
fn broken_scenes_exit_2_naming_file_line_and_key() {
    let dir = tmp("bad");
    // (what is changed, replacement, key that the message must name, line that it must name)
    let cases: &[(&str, &str, &str, Option<usize>)] = &[
        ("dx = 0.02", "dx = 0.02\nspeed = 3", "speed", Some(4)),
        ("density = 1000.0", "density = \"heavy\"", "fluid[0].density", Some(10)),
        ("density = 1000.0", "density = -5.0", "fluid[0].density", Some(10)),
        ("dx = 0.02", "dx = 0.0", "simulation.dx", Some(3)),
        ("dimension = 2", "dimension = 2\nh_over_dx = 9.0", "simulation.h_over_dx", Some(3)),
        ("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]", "simulation.gravity", Some(6)),
        ("dimension = 2", "dimension = 4", "simulation.dimension", Some(2)),
        ("dimension = 2", "dimension = 2\nkernel = \"sinc\"", "simulation.kernel", Some(3)),
        ("max = [0.2, 0.2] }", "max = [0.2, 0.2] }\nfluid = \"oil\"", "fill[0].fluid", Some(14)),
        ("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81]\ndomain = { min = [0.0, 0.0], max = [0.1, 0.1] }", "fill[0]", Some(13)),
        ("[[fluid]]\nname = \"water\"\ndensity = 1000.0\n", "", "fluid", None),
        ("open = [\"top\"]", "open = [\"lid\"]", "boundary[0].open[0]", Some(17)),
        // A dx typo asking for ~4e12 particles is refused before anything is allocated.
        ("dx = 0.02", "dx = 0.0000001", "simulation.dx", Some(3)),
    ];
    for (k, (from, to, key, line)) in cases.iter().enumerate() {
        assert!(GOOD.contains(from), "case {k}: pattern not found");
        let scene = write(&dir, &format!("bad{k}.toml"), &GOOD.replacen(from, to, 1));
        let out = dir.join(format!("out{k}"));
        for cmd in ["check", "run"] {
            let args: Vec<&str> = if cmd == "run" { vec!["run", &scene, "--out", out.to_str().unwrap()] } else { vec!["check", &scene] };
            let (code, _, err) = sph(&args);
            assert_eq!(code, 2, "case {k} ({cmd}): exit code {code}, stderr: {err}");
            assert!(err.contains(key), "case {k}: message does not name `{key}`: {err}");
            if let Some(l) = line {
                assert!(err.contains(&format!("bad{k}.toml:{l}:")), "case {k}: message does not name line {l}: {err}");
            }
            assert!(!err.contains("panicked"), "case {k}: {err}");
        }
        assert!(!out.exists(), "case {k}: output was written for a broken scene");
    }
    let (code, _, err) = sph(&["check", "/nonexistent/scene.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/scene.toml"), "{err}");
    let good = write(&dir, "good.toml", GOOD);
    let (code, _, err) = sph(&["check", &good, "--set", "simulation.dx"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = sph(&["check", &good, "--set", "fluid[3].density=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("fluid"), "{err}");
}

#[test]
fn unstable_run_exits_3_and_keeps_frames() {
    let dir = tmp("unstable");
    // Far too low a sound speed: the column compresses beyond the 10% density-error guard.
    let scene = write(&dir, "soft.toml", &GOOD.replace("density = 1000.0", "density = 1000.0\nsound_speed = 1.0").replace("end_time = 0.05", "end_time = 1.0"));
    let out = dir.join("out");
    let (code, _, err) = sph(&["run", &scene, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 3, "{err}");
    for needle in ["unstable at step", "t = ", "particle", "density_error"] {
        assert!(err.contains(needle), "message lacks `{needle}`: {err}");
    }
    let diag = std::fs::read_to_string(out.join("diagnostics.csv")).unwrap();
    assert!(diag.lines().count() >= 2, "frames before the failure are kept");
    let run = std::fs::read_to_string(out.join("run.json")).unwrap();
    assert!(run.contains("\"unstable\""), "{run}");
    let reader = std::process::Command::new(env!("CARGO_BIN_EXE_sph")).args(["render", out.to_str().unwrap()]).output().unwrap();
    assert!(reader.status.success(), "the frames written before the failure can be read back");
}

#[test]
fn set_errors_name_the_override_not_a_line() {
    let dir = tmp("set");
    let scene = write(&dir, "good.toml", GOOD);
    // (override, words the message must hold)
    let cases: &[(&str, &[&str])] = &[
        ("no_such_section.key=1", &["no_such_section"]),
        ("simulation.no_such_key=1", &["no_such_key"]),
        ("simulation.end_time=soon", &["simulation.end_time"]),
        ("fluid[0].density=\"heavy\"", &["fluid[0].density"]),
        ("simulation.dx=0.0", &["simulation.dx"]),
        ("fluid[0].density=-5", &["fluid[0].density"]),
    ];
    for (o, words) in cases {
        for cmd in ["check", "run"] {
            let out = dir.join("out");
            let mut args = vec![cmd, &scene, "--set", o];
            let outs = out.to_str().unwrap();
            if cmd == "run" {
                args.extend(["--out", outs]);
            }
            let (code, _, err) = sph(&args);
            assert_eq!(code, 2, "{o} ({cmd}): {err}");
            assert!(err.starts_with(&format!("error: --set {o}: ")), "{o} ({cmd}): the message does not name the override: {err}");
            assert!(!err.contains("good.toml:"), "{o} ({cmd}): the message names a line of the file: {err}");
            for w in *words {
                assert!(err.contains(w), "{o} ({cmd}): the message lacks `{w}`: {err}");
            }
            assert!(!out.exists(), "{o}: output written");
        }
    }
    // An error in the file itself still names its line, also when overrides are given.
    let bad = write(&dir, "bad.toml", &GOOD.replacen("dx = 0.02", "dx = 0.02\nspeed = 3", 1));
    let (code, _, err) = sph(&["check", &bad, "--set", "simulation.end_time=0.1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad.toml:4:") && err.contains("speed"), "{err}");
}

#[test]
fn sigint_and_sigterm_stop_between_steps_and_keep_readable_frames() {
    for sig in ["INT", "TERM"] {
        let dir = tmp(&format!("signal-{sig}"));
        let scene = write(&dir, "long.toml", &GOOD.replace("end_time = 0.05", "end_time = 1000.0"));
        let out = dir.join("out");
        let child = Command::new(env!("CARGO_BIN_EXE_sph"))
            .args(["run", &scene, "--out", out.to_str().unwrap(), "--threads", "1", "--quiet"])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("spawn sph");
        // Wait for the second frame (the first is written before the first step).
        let t0 = std::time::Instant::now();
        while std::fs::read_to_string(out.join("diagnostics.csv")).map(|d| d.lines().count()).unwrap_or(0) < 3 {
            assert!(t0.elapsed().as_secs() < 60, "no frame after 60 s");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill = Command::new("kill").args([&format!("-{sig}"), &child.id().to_string()]).status().unwrap();
        assert!(kill.success());
        let res = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&res.stderr);
        assert_eq!(res.status.code(), Some(130), "SIG{sig}: {err}");
        assert!(err.contains("interrupted at t = "), "SIG{sig}: {err}");
        let run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert_eq!(run["status"], "interrupted", "SIG{sig}");
        let frames = run["frames"].as_u64().unwrap() as usize;
        let diag = std::fs::read_to_string(out.join("diagnostics.csv")).unwrap();
        assert_eq!(diag.lines().count(), 1 + frames, "SIG{sig}: one diagnostics row per frame");
        let last_t: f64 = diag.lines().last().unwrap().split(',').nth(1).unwrap().parse().unwrap();
        assert!((last_t - run["time"].as_f64().unwrap()).abs() < 1e-9, "SIG{sig}: the last frame is the state at the interrupt");
        let (code, stdout, err) = sph(&["render", out.to_str().unwrap(), "--all", "--width", "100"]);
        assert_eq!(code, 0, "SIG{sig}: the frames can be read back: {err}");
        assert_eq!(stdout.lines().count(), frames);
    }
}

#[test]
fn export_writes_every_format_one_file_per_frame() {
    let dir = tmp("export");
    let out = dir.join("out");
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let case = repo.join("cases/hydrostatic_2d.toml");
    let (code, _, err) = sph(&[
        "run", case.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--threads", "1",
        "--set", "simulation.end_time=0.004", "--set", "simulation.output_interval=0.002", "--set", "simulation.dx=0.05",
    ]);
    assert_eq!(code, 0, "{err}");
    let outs = out.to_str().unwrap();
    let n: usize = {
        let (_, stdout, _) = sph(&["check", case.to_str().unwrap(), "--set", "simulation.dx=0.05"]);
        stdout.lines().find(|l| l.starts_with("particles:")).unwrap().split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    for (format, ext) in [("vtu", "vtu"), ("vtkhdf", "vtkhdf"), ("ply", "ply"), ("csv", "csv")] {
        let (code, stdout, err) = sph(&["export", outs, "--format", format, "--all"]);
        assert_eq!(code, 0, "{format}: {err}");
        let d = out.join("export").join(format);
        let files: Vec<String> = (0..3).map(|i| d.join(format!("frame_{i:06}.{ext}")).display().to_string()).collect();
        let mut expect = files.clone();
        if format == "vtu" {
            expect.push(d.join("frames.pvd").display().to_string());
        }
        assert_eq!(stdout.lines().collect::<Vec<_>>(), expect, "{format}: the files written, in order");
        let first = std::fs::read(&files[0]).unwrap();
        match format {
            "vtu" => {
                let head = String::from_utf8_lossy(&first[..first.len().min(3000)]).to_string();
                assert!(head.contains("<VTKFile type=\"UnstructuredGrid\""), "{head}");
                assert!(head.contains(&format!("NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\"")), "{head}");
                for f in ["velocity", "density", "pressure", "mass", "\"id\"", "kind", "material"] {
                    assert!(head.contains(f), "vtu lacks {f}");
                }
                let pvd = std::fs::read_to_string(d.join("frames.pvd")).unwrap();
                assert_eq!(pvd.matches("<DataSet timestep=").count(), 3, "{pvd}");
                assert!(pvd.contains("file=\"frame_000002.vtu\""), "{pvd}");
            }
            "vtkhdf" => assert_eq!(&first[..8], b"\x89HDF\r\n\x1a\n"),
            "ply" => {
                let head = String::from_utf8_lossy(&first[..400]).to_string();
                assert!(head.starts_with("ply\nformat binary_little_endian 1.0\n"), "{head}");
                assert!(head.contains(&format!("element vertex {n}\n")), "{head}");
                let end = first.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
                assert_eq!(first.len() - end, n * (9 * 8 + 4 + 1 + 4), "binary body: n records");
            }
            _ => {
                let text = String::from_utf8(first).unwrap();
                assert_eq!(text.lines().next().unwrap(), "id,kind,material,x,y,velocity_x,velocity_y,density,pressure,mass");
                assert_eq!(text.lines().count(), 1 + n);
            }
        }
    }
    // One frame, somewhere else; a bad format or frame is an argument error (exit 2).
    let dest = dir.join("dest");
    let (code, stdout, err) = sph(&["export", outs, "--format", "csv", "--frame", "1", "--dest", dest.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.trim(), dest.join("frame_000001.csv").display().to_string());
    let (code, _, err) = sph(&["export", outs, "--format", "obj"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--format") && err.contains("obj"), "{err}");
    let (code, _, err) = sph(&["export", outs, "--format", "csv", "--frame", "9"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = sph(&["export", dir.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(code, 2, "no particles.h5: {err}");
}

/// `sph check` lists a scene's joints; a bad joint exits 2 naming file, line and key, writing nothing.
#[test]
fn joints_are_checked_and_bad_joints_exit_2() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let case = root.join("cases/compound_pendulum_2d.toml");
    let (code, stdout, stderr) = sph(&["check", case.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("joint pivot: hinge upper at [0.0, 0.0] (to the world)") && stdout.contains("joint knee: hinge upper–lower"), "{stdout}");
    let dir = tmp("joints");
    let text = std::fs::read_to_string(&case).unwrap() + "\n[[joint]]\ntype = \"hinge\"\nbodies = [\"upper\", \"ghost\"]\nanchor = [0.0, -0.5]\n";
    let line = text.lines().position(|l| l.starts_with("bodies = [\"upper\", \"ghost\"]")).unwrap() + 1;
    let scene = write(&dir, "bad.toml", &text);
    let out = dir.join("out");
    let (code, _, stderr) = sph(&["run", &scene, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(&format!("bad.toml:{line}")) && stderr.contains("joint[2].bodies") && stderr.contains("`ghost`"), "{stderr}");
    assert!(!out.exists(), "nothing is written for a bad scene");
}

/// `sph run SCENE --resume DIR` (issue 18): a run interrupted by SIGINT and resumed to a later end
/// time writes the same diagnostics.csv, probes.csv and particles.xdmf, byte for byte, as a run
/// that went there at once (the interrupt's extra frame is dropped, no row is written twice); a
/// resume with another scene exits 2 naming the checkpoint and changes nothing.
#[test]
fn resume_after_sigint_equals_an_uninterrupted_run_and_other_scenes_exit_2() {
    let dir = tmp("resume");
    let scene = write(&dir, "long.toml", &GOOD.replace("end_time = 0.05", "end_time = 1000.0"));
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", &scene, "--out", out.to_str().unwrap(), "--threads", "1", "--quiet", "--set", "simulation.checkpoint_interval=0.005"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn sph");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(out.join("diagnostics.csv")).map(|d| d.lines().count()).unwrap_or(0) < 3 {
        assert!(t0.elapsed().as_secs() < 60, "no frame after 60 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let res = child.wait_with_output().unwrap();
    assert_eq!(res.status.code(), Some(130), "{}", String::from_utf8_lossy(&res.stderr));
    assert!(out.join("checkpoint.h5").exists(), "no checkpoint at the interrupt");
    let run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let end = format!("simulation.end_time={}", run["time"].as_f64().unwrap() + 0.02);
    let before = std::fs::read(out.join("diagnostics.csv")).unwrap();
    let (code, _, err) = sph(&["run", &scene, "--resume", out.to_str().unwrap(), "--set", &end, "--set", "fluid[0].density=1001", "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("checkpoint.h5") && err.contains("another scene"), "{err}");
    assert!(std::fs::read(out.join("diagnostics.csv")).unwrap() == before, "a refused resume changed diagnostics.csv");
    let (code, _, err) = sph(&["run", &scene, "--resume", out.to_str().unwrap(), "--set", &end, "--set", "simulation.checkpoint_interval=0.005", "--threads", "2", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let full = dir.join("full");
    let (code, _, err) = sph(&["run", &scene, "--out", full.to_str().unwrap(), "--set", &end, "--quiet"]);
    assert_eq!(code, 0, "{err}");
    for f in ["diagnostics.csv", "probes.csv", "particles.xdmf"] {
        assert!(std::fs::read(out.join(f)).unwrap() == std::fs::read(full.join(f)).unwrap(), "{f}: resumed and uninterrupted runs differ");
    }
    let (code, _, err) = sph(&["run", &scene, "--resume", dir.join("nothing").to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no checkpoint"), "{err}");
}

/// `sph check SCENE | head -1`: the output pipe closes early; sph ends quietly (exit 0, no panic
/// message), as command-line tools do.
#[test]
fn check_into_a_closed_pipe_ends_quietly() {
    use std::process::Stdio;
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/cad_tank_3d.toml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sph")).args(["check", scene.to_str().unwrap()]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take()); // the reader goes away before sph writes
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("panicked"), "status {:?}: {err}", out.status);
}
