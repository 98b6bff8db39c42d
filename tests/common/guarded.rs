//! Runs that must either complete or be stopped by the stability guard with a clear message, with
//! every written frame finite (the stability tests of both schemes).

use sph_core::io::read_output;
use sph_core::{Error, Frame, Output, Simulation};
use std::path::PathBuf;

/// How a run ended.
#[derive(Debug)]
pub enum Outcome {
    Completed,
    /// Stopped by the guard; the message.
    Stopped(String),
}

pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-stability-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

pub fn all_finite(f: &Frame) -> bool {
    f.position.iter().chain(&f.velocity).chain(&f.density).chain(&f.pressure).chain(&f.mass).all(|v| v.is_finite())
}

/// Run to `until` writing frames, then check: the outcome is completion or a guard stop whose
/// message names step, time, particle and quantity; every written frame is finite; nothing panics
/// (a panic fails the test).
pub fn drive(sim: &mut Simulation, until: f64, name: &str) -> Outcome {
    let dir = tmp(name);
    let mut out = Output::create(&dir, sim).unwrap_or_else(|e| panic!("{e}"));
    let r = sim.run(Some(until), Some(&mut out), &mut |_| true);
    let outcome = match r {
        Ok(_) => Outcome::Completed,
        Err(Error::Unstable(e)) => {
            let m = e.to_string();
            for part in ["unstable at step", "(t = ", "particle ", &e.quantity] {
                assert!(m.contains(part), "{name}: guard message lacks '{part}': {m}");
            }
            assert!(
                ["position", "velocity", "density", "density_error", "outside_domain", "overlap"].contains(&e.quantity.as_str()),
                "{name}: unknown quantity in {m}"
            );
            Outcome::Stopped(m)
        }
        Err(e) => panic!("{name}: neither completed nor stopped by the guard: {e}"),
    };
    let reader = read_output(&dir).unwrap_or_else(|e| panic!("{e}"));
    assert!(!reader.is_empty(), "{name}: no frame written");
    for i in 0..reader.len() {
        let f = reader.frame(i).unwrap_or_else(|e| panic!("{e}"));
        assert!(all_finite(&f), "{name}: frame {i} (t = {}) holds a non-finite value", f.time);
    }
    let _ = std::fs::remove_dir_all(&dir);
    outcome
}

