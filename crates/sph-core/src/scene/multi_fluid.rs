//! Scenes with several fluids (Monaghan & Rafiee 2013, "A simple SPH algorithm for multi-fluid
//! flow with high density ratios", Int. J. Numer. Meth. Fluids 71, 537): which fluids the fills
//! use, the sound speeds and background pressure derived where the scene gives none, and the
//! hydrostatic start of stacked fluids. `docs/scenes.md` (several fluids) states the rules.

use super::geometry::Region;
use super::validate::Ctx;
use super::{Scene, SchemeKind};
use crate::error::SceneError;
use crate::physics::{Material, MultiFluid};

/// Default ε of the interface repulsion (Monaghan & Rafiee 2013, eq. 2.14, as re-implemented in
/// jax-sph; the paper's value was not available to check).
pub const DEFAULT_REPULSION: f64 = 0.08;

/// The multi-fluid formulation when the fills use more than one fluid (`used[f]`), else `None`.
///
/// Derived values, in `materials` (which hold each fluid's own or default sound speed):
/// - a fluid that gives neither `sound_speed` nor `reference_speed` gets ρ₀c² equal to that of
///   the densest fluid, c = c_dense √(ρ_dense/ρ₀): every fluid then compresses by the same
///   fraction under the same pressure change (about 1% with the default c of the densest), so a
///   light bubble keeps its volume. At 1000:1 that is c ≈ 32 c_water: the price of a weakly
///   compressible light phase, paid in the time step (`sph check` prints it);
/// - every fluid takes the largest `background_pressure` given (a shared background pressure: the
///   pressures of two fluids at rest must match across their interface).
pub(super) fn assemble(scene: &Scene, cx: &Ctx, used: &[bool], materials: &mut [Material]) -> Result<Option<MultiFluid>, SceneError> {
    let s = &scene.simulation;
    let n_used = used.iter().filter(|&&u| u).count();
    if let Some(e) = s.interface_repulsion {
        if !(e >= 0.0 && e.is_finite()) {
            return Err(cx.err("simulation.interface_repulsion", format!("ε must be ≥ 0, got {e}")));
        }
    }
    if n_used < 2 {
        return Ok(None);
    }
    if s.scheme == SchemeKind::Dfsph {
        return Err(cx.err(
            "simulation.scheme",
            "the fills use several fluids, which the divergence-free scheme does not model yet: use scheme = \"wcsph\" (the default)",
        ));
    }
    let dense = densest(scene, used).expect("two used fluids");
    let (rho_d, c_d) = (materials[dense].eos.rho0, materials[dense].eos.c0);
    for (f, m) in materials.iter_mut().enumerate() {
        if derives_sound_speed(scene, used, f) {
            m.eos.c0 = c_d * (rho_d / m.eos.rho0).sqrt();
        }
    }
    let background = (0..materials.len()).filter(|&f| used[f]).map(|f| materials[f].eos.background).fold(f64::MIN, f64::max);
    for m in materials.iter_mut() {
        m.eos.background = background;
    }
    Ok(Some(MultiFluid { repulsion: s.interface_repulsion.unwrap_or(DEFAULT_REPULSION) }))
}

/// The densest fluid the fills use, when they use more than one.
fn densest(scene: &Scene, used: &[bool]) -> Option<usize> {
    if used.iter().filter(|&&u| u).count() < 2 {
        return None;
    }
    (0..scene.fluid.len()).filter(|&f| used[f]).max_by(|&a, &b| scene.fluid[a].density.total_cmp(&scene.fluid[b].density))
}

/// True when fluid `f` takes its sound speed from the densest fluid ([`assemble`]): several fluids
/// are used, `f` is not the densest, and it gives neither `sound_speed` nor `reference_speed`.
pub(super) fn derives_sound_speed(scene: &Scene, used: &[bool], f: usize) -> bool {
    let cfg = &scene.fluid[f];
    densest(scene, used).is_some_and(|d| d != f) && cfg.sound_speed.is_none() && cfg.reference_speed.is_none()
}

/// Hydrostatic gauge pressure at `x` under stacked fluids: g ∫ ρ₀(s) ds along `up` from x to
/// `top`, where ρ₀(s) is the rest density of the fill that holds the point (the last fill in
/// scene order, as later fills replace earlier ones; 0 outside every fill). `fills` are each
/// fill's region and its fluid's rest density; the integral is a midpoint sum with steps of at
/// most dx/8, exact for layers whose interfaces lie on the step grid.
pub(super) fn column_pressure(x: &[f64], up: &[f64], g: f64, top: f64, dx: f64, fills: &[(&Region, f64)]) -> f64 {
    let height: f64 = x.iter().zip(up).map(|(a, b)| a * b).sum();
    let length = top - height;
    if length <= 0.0 {
        return 0.0;
    }
    let n = (length / (0.125 * dx)).ceil() as usize;
    let ds = length / n as f64;
    let mut p = [0.0f64; 3];
    let mut sum = 0.0;
    for k in 0..n {
        let s = (k as f64 + 0.5) * ds;
        for (a, (xa, ua)) in x.iter().zip(up).enumerate() {
            p[a] = xa + ua * s;
        }
        let pt = &p[..x.len()];
        if let Some((_, rho0)) = fills.iter().rev().find(|(r, _)| (r.inside)(pt)) {
            sum += rho0 * ds;
        }
    }
    g * sum
}
