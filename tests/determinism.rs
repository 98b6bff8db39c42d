//! Results do not depend on the number of threads: the same scene run on 1 and on 2 rayon threads
//! writes identical frames (every particle's position, velocity, density and pressure bit for
//! bit), identical diagnostics (sums are taken in a fixed order, `sph_core::reduce`) and identical
//! body states. Cases: the dam break (boundary force walls, every optional term of the case),
//! the floating box (a pressure-coupled body, dynamic-particle walls), the swimmer (three bodies
//! linked by driven hinges), and the floating box with dfsph.

mod common;
use common::*;

fn run(case_name: &str, overrides: &[&str], threads: usize, t_end: f64) -> (sph_core::Frame, String, Vec<sph_core::simulation::BodyState>) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut sim = case(case_name, overrides);
        advance(&mut sim, t_end);
        (sim.frame(), sim.diagnostics().csv_row(), sim.bodies())
    })
}

fn same_on_1_and_2_threads(case_name: &str, overrides: &[&str], t_end: f64) {
    let (f1, d1, b1) = run(case_name, overrides, 1, t_end);
    let (f2, d2, b2) = run(case_name, overrides, 2, t_end);
    assert!(f1.step > 50, "{case_name}: only {} steps", f1.step);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(f1.id, f2.id);
    for (name, a, b) in [("position", &f1.position, &f2.position), ("velocity", &f1.velocity, &f2.velocity), ("density", &f1.density, &f2.density), ("pressure", &f1.pressure, &f2.pressure)] {
        assert_eq!(bits(a), bits(b), "{case_name}: {name} differs between 1 and 2 threads");
    }
    assert_eq!(d1, d2, "{case_name}: diagnostics differ");
    assert_eq!(b1, b2, "{case_name}: bodies differ");
    println!("{case_name}: {} particles, {} steps: identical on 1 and 2 threads", f1.len(), f1.step);
}

#[test]
fn dam_break_frames_are_identical_on_1_and_2_threads() {
    same_on_1_and_2_threads("dam_break_2d", &["simulation.dx=0.0073"], 0.05);
}

#[test]
fn floating_body_frames_are_identical_on_1_and_2_threads() {
    same_on_1_and_2_threads("floating_box_2d", &["simulation.dx=0.04"], 0.1);
}

#[test]
fn linked_swimmer_frames_are_identical_on_1_and_2_threads() {
    // Joints with gaits (the Lagrange-multiplier solve is serial) between pressure-coupled bodies.
    same_on_1_and_2_threads("swimmer_2d", &[], 0.05);
}

#[test]
fn dfsph_floating_body_frames_are_identical_on_1_and_2_threads() {
    // The body's pressure reaction is summed serially over the fluid (scheme/dfsph/bodies.rs); past
    // fixed_until (0.3 s) the box moves.
    same_on_1_and_2_threads("floating_box_2d", &["simulation.dx=0.02", "simulation.scheme=dfsph", "simulation.h_over_dx=1.3", "simulation.dfsph.max_dt=1e-3"], 0.4);
}
