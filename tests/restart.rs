//! Checkpoint and restart (issue 18, item 1): a run stopped part way and resumed from its
//! checkpoint writes the same output as a run that never stopped, bit for bit: every dataset of
//! every frame of `particles.h5` (bodies included), and every CSV file and `particles.xdmf` byte
//! for byte (rows appended after the checkpoint's, none twice). Three scenes cover what a
//! checkpoint carries: the skinned swimmer (three bodies on two driven hinges, a skin, periodic, density
//! diffusion, viscosity), the dam break with the divergence-free scheme (its warm starts and
//! solver statistics, a probe), and the still tank (force and elevation gauges), and a 3D dam break hitting a free sphere, and a floating box with dfsph. Each resumes
//! once from a periodic checkpoint after a simulated crash (frames and rows written after that
//! checkpoint are dropped) and once from the checkpoint of an interrupt (whose extra frame, as
//! `sph run` writes it, is dropped too). Refusals: another scene, another format version.

mod common;
use common::*;
use sph_core::io::checkpoint;
use sph_core::{Error, Output, Simulation};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-restart-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A case of `cases/` by name, or a scene given as TOML text (the test's own scenes).
fn build(case_name: &str, overrides: &[&str]) -> Simulation {
    match case_name {
        "body_3d" => scene(BODY_3D, overrides),
        _ => case(case_name, overrides),
    }
}

/// A 3D dam break with a free sphere in its path (a 3D body: quaternion, angular momentum).
const BODY_3D: &str = r#"
[simulation]
dimension = 3
dx = 0.02
h_over_dx = 2.0
end_time = 0.1
output_interval = 0.02
checkpoint_interval = 0.03
gravity = [0.0, 0.0, -9.81]
artificial_viscosity = 0.02

[[fluid]]
name = "water"
density = 1000.0
reference_speed = 3.0

[[fill]]
box = { min = [0.0, 0.0, 0.0], max = [0.12, 0.12, 0.2] }

[[boundary]]
model = "adami2012"
box = { min = [0.0, 0.0, 0.0], max = [0.32, 0.12, 0.3] }
open = ["z+"]

[[body]]
name = "ball"
sphere = { center = [0.22, 0.06, 0.07], radius = 0.05 }
density = 700.0
"#;

/// Run to the end into `dir`; or stop after `stop` steps (an interrupt), then either checkpoint
/// and write the extra frame as `sph run` does (`interrupt`), or leave the files as a crash would.
fn run_into(sim: &mut Simulation, dir: &Path, stop: Option<u64>, interrupt: bool) {
    let mut out = Output::create(dir, sim).unwrap();
    let r = sim.run(None, Some(&mut out), &mut |p| stop.is_none_or(|s| p.steps < s));
    match (r, stop) {
        (Ok(_), None) => {}
        (Err(Error::Interrupted), Some(_)) => {
            if interrupt {
                sim.write_checkpoint(&out, "interrupted").unwrap();
                out.write_frame(sim).unwrap();
            }
        }
        (r, _) => panic!("unexpected outcome {:?}", r.err()),
    }
}

/// Every dataset of every frame of two `particles.h5` files, bit for bit.
fn same_frames(a: &Path, b: &Path) -> usize {
    use hdf5::types::{IntSize, TypeDescriptor};
    let (fa, fb) = (hdf5::File::open(a.join("particles.h5")).unwrap(), hdf5::File::open(b.join("particles.h5")).unwrap());
    let (ga, gb) = (fa.group("frames").unwrap(), fb.group("frames").unwrap());
    let (mut na, mut nb) = (ga.member_names().unwrap(), gb.member_names().unwrap());
    na.sort();
    nb.sort();
    assert_eq!(na, nb, "frame names differ");
    for name in &na {
        let (x, y) = (ga.group(name).unwrap(), gb.group(name).unwrap());
        for attr in ["time", "step"] {
            let (p, q): (f64, f64) = (x.attr(attr).unwrap().read_scalar().unwrap(), y.attr(attr).unwrap().read_scalar().unwrap());
            assert_eq!(p.to_bits(), q.to_bits(), "frame {name}: {attr}");
        }
        let (mut da, db) = (x.member_names().unwrap(), { let mut v = y.member_names().unwrap(); v.sort(); v });
        da.sort();
        assert_eq!(da, db, "frame {name}: datasets differ");
        for d in &da {
            let (p, q) = (x.dataset(d).unwrap(), y.dataset(d).unwrap());
            assert_eq!(p.shape(), q.shape(), "frame {name}/{d}: shape");
            match p.dtype().unwrap().to_descriptor().unwrap() {
                TypeDescriptor::Float(_) => {
                    let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
                    assert!(bits(p.read_raw::<f64>().unwrap()) == bits(q.read_raw::<f64>().unwrap()), "frame {name}/{d} differs");
                }
                TypeDescriptor::Unsigned(IntSize::U1 | IntSize::U2 | IntSize::U4 | IntSize::U8) => {
                    assert!(p.read_raw::<u64>().unwrap() == q.read_raw::<u64>().unwrap(), "frame {name}/{d} differs");
                }
                t => panic!("frame {name}/{d}: unexpected type {t}"),
            }
        }
    }
    na.len()
}

/// The text files of two runs, byte for byte.
fn same_files(a: &Path, b: &Path) -> Vec<String> {
    let mut checked = Vec::new();
    for f in ["particles.xdmf", "diagnostics.csv", "probes.csv", "gauges.csv", "bodies.csv", "joints.csv", "springs.csv"] {
        let (pa, pb) = (a.join(f), b.join(f));
        assert_eq!(pa.exists(), pb.exists(), "{f}: present in one run only");
        if pa.exists() {
            assert!(std::fs::read(&pa).unwrap() == std::fs::read(&pb).unwrap(), "{f} differs");
            checked.push(f.to_string());
        }
    }
    checked
}

/// Run `case_name` whole; then stopped after the fraction `stop` of its steps and resumed (crash
/// after a periodic checkpoint, and interrupt), and compare.
fn resumes_bit_for_bit(case_name: &str, overrides: &[&str], stop: f64) {
    let t0 = std::time::Instant::now();
    // Directories named by the case and its overrides: two tests may run one case at once.
    let tag = format!("{case_name}-{:x}", overrides.iter().flat_map(|o| o.bytes()).fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)));
    let full = tmp(&format!("{tag}-full"));
    let mut a = build(case_name, overrides);
    run_into(&mut a, &full, None, false);
    let stop = (a.steps() as f64 * stop) as u64;
    assert!(a.steps() > 40, "{case_name}: only {} steps", a.steps());
    for interrupt in [false, true] {
        let dir = tmp(&format!("{tag}-{interrupt}"));
        let mut b = build(case_name, overrides);
        run_into(&mut b, &dir, Some(stop), interrupt);
        let at = checkpoint::read_header(&dir.join(checkpoint::FILE)).unwrap();
        assert_eq!(at.status, if interrupt { "interrupted" } else { "periodic" });
        assert!(if interrupt { at.step == stop } else { at.step < stop }, "{case_name}: checkpoint at step {}", at.step);
        drop(b);
        let mut c = build(case_name, overrides);
        let mut out = c.resume(&dir).unwrap();
        assert_eq!(c.steps(), at.step);
        c.run(None, Some(&mut out), &mut |_| true).unwrap();
        drop(out);
        let frames = same_frames(&full, &dir);
        let files = same_files(&full, &dir);
        assert_eq!(c.frame(), a.frame(), "{case_name}: final state differs");
        assert_eq!(c.bodies(), a.bodies());
        assert_eq!(c.open_boundary_totals(), a.open_boundary_totals());
        assert_eq!(c.peak_density_error(), a.peak_density_error());
        assert_eq!(c.solver_stats(), a.solver_stats());
        assert_eq!(c.warnings(), a.warnings());
        let size = std::fs::metadata(dir.join(checkpoint::FILE)).unwrap().len();
        println!(
            "{case_name} ({}): resumed at step {} of {}: {frames} frames and {files:?} identical; checkpoint {size} B, {:.1} B/particle",
            if interrupt { "interrupt" } else { "crash after a periodic checkpoint" },
            at.step,
            a.steps(),
            size as f64 / a.n_particles() as f64
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&full);
    println!("{case_name}: {:.1} s", t0.elapsed().as_secs_f64());
}

#[test]
fn swimmer_bodies_joints_and_skin_resume_bit_for_bit() {
    resumes_bit_for_bit("swimmer_skin_2d", &["simulation.dx=0.02", "simulation.end_time=0.4", "simulation.checkpoint_interval=0.07"], 0.6);
}

/// The raft's hinge spring–damper: its last power and torque (joints.csv) come from the checkpoint.
#[test]
fn raft_hinge_damper_resumes_bit_for_bit() {
    resumes_bit_for_bit("raft_2d", &["simulation.dx=0.025", "simulation.end_time=0.3", "simulation.checkpoint_interval=0.07", "joint[0].stiffness=20.0"], 0.6);
}

#[test]
fn dfsph_dam_break_resumes_bit_for_bit() {
    resumes_bit_for_bit(
        "dam_break_2d",
        &["simulation.dx=0.0073", "simulation.scheme=dfsph", "boundary[0].model=adami2012", "simulation.end_time=0.15", "simulation.checkpoint_interval=0.04"],
        0.6,
    );
}

#[test]
fn dfsph_floating_box_resumes_bit_for_bit() {
    // A free body with dfsph: its state, its particles' rigid velocity and the solver's warm starts.
    resumes_bit_for_bit(
        "floating_box_2d",
        &["simulation.dx=0.04", "simulation.scheme=dfsph", "simulation.h_over_dx=1.3", "simulation.end_time=0.6", "simulation.checkpoint_interval=0.2"],
        0.6,
    );
}

/// 3D joints (revolute, to the world and between bodies): more rows per joint in the checkpoint.
#[test]
fn three_d_joints_resume_bit_for_bit() {
    resumes_bit_for_bit("compound_pendulum_3d", &["simulation.end_time=0.3", "simulation.checkpoint_interval=0.07", "joint[1].damping=0.05"], 0.6);
}

#[test]
fn body_3d_resumes_bit_for_bit() {
    resumes_bit_for_bit("body_3d", &[], 0.6);
}

/// Open boundaries: the next free id, the inlet buffers' ids and what crossed each boundary come
/// from the checkpoint (particles created and removed before and after the stop).
#[test]
fn channel_through_open_boundaries_resumes_bit_for_bit() {
    resumes_bit_for_bit("channel_inlet_2d", &["simulation.end_time=0.6", "simulation.output_interval=0.1", "simulation.checkpoint_interval=0.2"], 0.6);
}

/// Two fluids entering through their own inlets: the inlet buffers' ids of both fluid sets.
#[test]
fn two_fluid_channel_resumes_bit_for_bit() {
    resumes_bit_for_bit("channel_two_fluids_2d", &["simulation.end_time=0.6", "simulation.output_interval=0.1", "simulation.checkpoint_interval=0.2"], 0.6);
}

#[test]
fn still_tank_gauges_resume_bit_for_bit() {
    resumes_bit_for_bit("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.3", "simulation.checkpoint_interval=0.1"], 0.6);
}

/// A run to t1 (its checkpoint at the stop) continued to t2 with a later `end_time` equals a
/// run straight to t2. The output interval is given (else it follows end_time and the scenes
/// differ) and a binary fraction, so that t1 is exactly on the output times the run to t2 adds
/// up (with 0.05, the third output time is 0.15000000000000002 and a run to 0.15 clips its last
/// step one ulp shorter).
#[test]
fn a_finished_run_continues_to_a_later_end_time() {
    let base = ["simulation.dx=0.04", "simulation.output_interval=0.0625"];
    let (full, part) = (tmp("tank-t2"), tmp("tank-t1"));
    let mut a = build("still_tank_2d", &[&base[..], &["simulation.end_time=0.25"]].concat());
    run_into(&mut a, &full, None, false);
    let mut b = build("still_tank_2d", &[&base[..], &["simulation.end_time=0.125"]].concat());
    run_into(&mut b, &part, None, false);
    assert_eq!(checkpoint::read_header(&part.join(checkpoint::FILE)).unwrap().status, "completed");
    let (mut c, mut out) = Simulation::resume_dir(&part, &[&base[..], &["simulation.end_time=0.25"]].concat().iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap();
    c.run(None, Some(&mut out), &mut |_| true).unwrap();
    drop(out);
    same_frames(&full, &part);
    same_files(&full, &part);
    assert_eq!(c.frame(), a.frame());
    for d in [full, part] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Another scene, another dimension or another format version is refused, naming the file,
/// before anything in the directory changes.
#[test]
fn checkpoints_of_another_scene_or_version_are_refused() {
    let dir = tmp("refuse");
    let mut a = build("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.05"]);
    run_into(&mut a, &dir, None, false);
    let before = std::fs::read(dir.join("diagnostics.csv")).unwrap();
    let path = dir.join(checkpoint::FILE);
    let mut other = build("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.05", "fluid[0].density=1001"]);
    match other.resume(&dir) {
        Err(Error::Scene(e)) => {
            assert_eq!(e.file, path.display().to_string());
            assert!(e.to_string().contains("another scene"), "{e}");
        }
        r => panic!("resumed another scene: {:?}", r.err()),
    }
    let mut three = build("dam_break_3d", &["simulation.dx=0.04"]);
    assert!(matches!(three.resume(&dir), Err(Error::Scene(_))));
    let (mut h, s) = checkpoint::read(&path).unwrap();
    h.format_version = checkpoint::FORMAT_VERSION + 1;
    checkpoint::write(&dir, &h, &s).unwrap();
    match build("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.05"]).resume(&dir) {
        Err(Error::Scene(e)) => assert!(e.to_string().contains("format version"), "{e}"),
        r => panic!("resumed another format: {:?}", r.err()),
    }
    assert!(std::fs::read(dir.join("diagnostics.csv")).unwrap() == before, "a refused resume changed diagnostics.csv");
    match build("still_tank_2d", &["simulation.dx=0.04"]).resume(&tmp("none")) {
        Err(Error::Scene(e)) => assert!(e.to_string().contains("no checkpoint"), "{e}"),
        r => panic!("resumed nothing: {:?}", r.err()),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Writing is atomic: a stale temporary file from a crash mid-write is replaced, and the
/// checkpoint in place stays readable until the new one is renamed over it.
#[test]
fn checkpoint_write_replaces_a_stale_temporary_file() {
    let dir = tmp("atomic");
    let mut a = build("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.05"]);
    run_into(&mut a, &dir, None, false);
    std::fs::write(dir.join(format!(".{}.tmp", checkpoint::FILE)), b"half a checkpoint").unwrap();
    assert!(checkpoint::read(&dir.join(checkpoint::FILE)).is_ok());
    let mut b = build("still_tank_2d", &["simulation.dx=0.04", "simulation.end_time=0.05"]);
    let out = b.resume(&dir).unwrap();
    b.write_checkpoint(&out, "periodic").unwrap();
    assert!(!dir.join(format!(".{}.tmp", checkpoint::FILE)).exists());
    assert_eq!(checkpoint::read_header(&dir.join(checkpoint::FILE)).unwrap().status, "periodic");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Cost of a checkpoint (not in CI: `cargo test --release --test restart checkpoint_cost --
/// --ignored --nocapture`): write and resume times and size for `cases/dam_break_3d.toml`.
#[test]
#[ignore]
fn checkpoint_cost() {
    let dir = tmp("cost");
    let mut a = build("dam_break_3d", &["simulation.max_steps=2"]);
    run_into(&mut a, &dir, None, false);
    let out = build("dam_break_3d", &["simulation.max_steps=2"]).resume(&dir).unwrap();
    let t = std::time::Instant::now();
    a.write_checkpoint(&out, "periodic").unwrap();
    let write = t.elapsed().as_secs_f64();
    drop(out);
    let mut b = build("dam_break_3d", &["simulation.max_steps=2"]);
    let t = std::time::Instant::now();
    b.resume(&dir).unwrap();
    let read = t.elapsed().as_secs_f64();
    let size = std::fs::metadata(dir.join(checkpoint::FILE)).unwrap().len();
    println!(
        "dam_break_3d: {} particles, checkpoint {size} B ({:.1} B/particle), write {write:.3} s, read + restore {read:.3} s",
        a.n_particles(),
        size as f64 / a.n_particles() as f64
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `simulation.sample_interval`: the time series (diagnostics, gauges) get a row every 0.025 s
/// while frames come every 0.1 s, and such a run resumes bit for bit (the next row's time is in
/// the checkpoint). Without the key, one row per frame (as before the key existed).
#[test]
fn time_series_sampled_between_frames_resume_bit_for_bit() {
    let sets = ["simulation.dx=0.04", "simulation.end_time=0.3", "simulation.checkpoint_interval=0.1", "simulation.output_interval=0.1", "simulation.sample_interval=0.025"];
    let dir = tmp("sample-interval");
    let mut sim = build("still_tank_2d", &sets);
    run_into(&mut sim, &dir, None, false);
    let rows = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap().lines().count() - 1;
    let frames = hdf5::File::open(dir.join("particles.h5")).unwrap().group("frames").unwrap().member_names().unwrap().len();
    println!("frames {frames}, gauges.csv rows {}, diagnostics.csv rows {}", rows("gauges.csv"), rows("diagnostics.csv"));
    assert_eq!(frames, 4, "frames at 0, 0.1, 0.2, 0.3 s");
    assert_eq!(rows("gauges.csv"), 13, "gauge rows at 0, 0.025, ..., 0.3 s");
    assert_eq!(rows("diagnostics.csv"), 13);
    let times: Vec<f64> = std::fs::read_to_string(dir.join("gauges.csv")).unwrap().lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    for (k, t) in times.iter().enumerate() {
        assert!((t - 0.025 * k as f64).abs() < 1e-9, "row {k} at t = {t}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    resumes_bit_for_bit("still_tank_2d", &sets, 0.6);
    let plain = tmp("sample-interval-default");
    let mut sim = build("still_tank_2d", &sets[..4]);
    run_into(&mut sim, &plain, None, false);
    assert_eq!(std::fs::read_to_string(plain.join("gauges.csv")).unwrap().lines().count() - 1, 4, "one row per frame by default");
    let _ = std::fs::remove_dir_all(&plain);
}
