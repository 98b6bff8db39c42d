//! Taylor-Green vortex at Re = 100: the kinetic energy must decay at the exact rate -16π²/Re
//! (= -1.579 per unit time) within 10% over the first time unit (least-squares fit of ln KE).
//!
//! Tolerance: the 10%. Measured: +1.8% with particle shifting (A = 20, h/dx = 1.5, 50²).

mod common;
use common::*;
use std::f64::consts::PI;

#[test]
fn kinetic_energy_decays_at_the_exact_rate() {
    let mut sim = case("taylor_green_2d", &[]);
    let slope = kinetic_decay_rate(&mut sim);
    let exact = -16.0 * PI * PI / 100.0;
    println!("decay rate {slope:.4} (exact {exact:.4}): {:+.1}%", 100.0 * (slope / exact - 1.0));
    assert!((slope / exact - 1.0).abs() < 0.10, "decay rate {slope} vs {exact}");
}
