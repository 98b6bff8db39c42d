//! Linked bodies (`[[joint]]`, `[[spring]]`; issue 14): a compound pendulum of two hinged bars in
//! air against small-angle theory, its energy and hinge residual, and the scene errors.
//!
//! **Small-angle theory of the compound pendulum.** Bar 1 (mass m₁, moment of inertia I₁ about its
//! centre, centre c₁ below the pivot) hangs from a hinge to the world; bar 2 (m₂, I₂, centre c₂
//! below its own hinge) hangs from a hinge L₁ below the pivot. With θ₁, θ₂ the bars' absolute
//! angles from the vertical, T = ½(I₁ + m₁c₁²)θ̇₁² + ½m₂(L₁θ̇₁ + c₂θ̇₂)² + ½I₂θ̇₂² (to second order)
//! and V = g[(m₁c₁ + m₂L₁)(1 − cos θ₁) + m₂c₂(1 − cos θ₂)], so M θ̈ + K θ = 0 with
//! M = [[I₁ + m₁c₁² + m₂L₁², m₂L₁c₂], [m₂L₁c₂, I₂ + m₂c₂²]] = [[a, b], [b, d]] and
//! K = g diag(m₁c₁ + m₂L₁, m₂c₂) = diag(k₁, k₂). The normal frequencies ω² = λ solve
//! det(K − λM) = (ad − b²)λ² − (a k₂ + d k₁)λ + k₁k₂ = 0, with mode shape v = (λb, k₁ − λa).
//! Started from θ = 0 with θ̇ = ε ω v the bars swing in that mode alone, θ = ε v sin ωt, of period
//! T = 2π/ω (amplitude correction ε²/16 ≈ 6e-6 at ε = 0.01, below the 0.5% tolerance).

mod common;
use common::*;
use sph_core::Simulation;

const G: f64 = 9.81;
/// Bar width and length [m], mass [kg per metre of depth].
const W: f64 = 0.04;
const L: f64 = 0.5;
const M: f64 = 1.0;

fn inertia() -> f64 {
    M * (W * W + L * L) / 12.0
}

/// (ω, v₂/v₁) of the slow (in-phase) normal mode of two equal bars (module documentation).
fn slow_mode() -> (f64, f64) {
    let (c, i) = (0.5 * L, inertia());
    let (a, b, d) = (i + M * c * c + M * L * L, M * L * c, i + M * c * c);
    let (k1, k2) = (G * (M * c + M * L), G * M * c);
    let (qa, qb, qc) = (a * d - b * b, a * k2 + d * k1, k1 * k2);
    let lambda = (qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    (lambda.sqrt(), (k1 - lambda * a) / (lambda * b))
}

/// The compound pendulum of `cases/compound_pendulum_2d.toml`, started hanging straight with
/// angular velocities `w1`, `w2` (and the consistent centre velocities), fixed step `dt`.
fn pendulum(dt: f64, w1: f64, w2: f64) -> Simulation {
    pendulum_with(dt, w1, w2, "")
}

/// [`pendulum`] with `knee` (TOML lines) added to the knee joint's table.
fn pendulum_with(dt: f64, w1: f64, w2: f64, knee: &str) -> Simulation {
    let (c, i) = (0.5 * L, inertia());
    let text = format!(
        r#"
[simulation]
dimension = 2
dx = 0.02
end_time = 10.0
dt = {dt}
gravity = [0.0, -{G}]
domain = {{ min = [-2.0, -2.0], max = [2.0, 1.0] }}

[[body]]
name = "upper"
box = {{ min = [-{hw}, -{L}], max = [{hw}, 0.0] }}
mass = {M}
inertia = {i}
angular_velocity = {w1}
velocity = [{v1}, 0.0]

[[body]]
name = "lower"
box = {{ min = [-{hw}, -{L2}], max = [{hw}, -{L}] }}
mass = {M}
inertia = {i}
angular_velocity = {w2}
velocity = [{v2}, 0.0]

[[joint]]
name = "pivot"
type = "hinge"
bodies = ["upper"]
anchor = [0.0, 0.0]

[[joint]]
name = "knee"
type = "hinge"
bodies = ["upper", "lower"]
anchor = [0.0, -{L}]
{knee}
"#,
        hw = 0.5 * W,
        L2 = 2.0 * L,
        v1 = w1 * c,
        v2 = w1 * L + w2 * c,
    );
    scene(&text, &[])
}

/// Kinetic + potential energy of the bars [J per metre].
fn energy(sim: &Simulation) -> f64 {
    sim.bodies()
        .iter()
        .map(|b| {
            let v2: f64 = b.velocity.iter().map(|x| x * x).sum();
            0.5 * b.mass * v2 + 0.5 * inertia() * b.angular_velocity[2].powi(2) + b.mass * G * b.position[1]
        })
        .sum()
}

#[test]
fn compound_pendulum_swings_at_the_small_angle_period() {
    let (omega, ratio) = slow_mode();
    let eps = 0.01;
    let mut sim = pendulum(1e-3, eps * omega, eps * omega * ratio);
    let period = std::f64::consts::TAU / omega;
    // Upward zero crossings of θ₁ (the pivot joint's angle), interpolated within the step.
    let mut crossings = Vec::new();
    let (mut t_prev, mut a_prev) = (0.0, 0.0);
    let mut worst_ratio = 0.0f64;
    while sim.time() < 3.2 * period {
        let t_next = sim.time() + 1e-3;
        sim.step_toward(t_next).unwrap();
        let (j, _) = sim.joints();
        let (t, a) = (sim.time(), j[0].angle);
        if a_prev < 0.0 && a >= 0.0 {
            crossings.push(t_prev + (t - t_prev) * (-a_prev) / (a - a_prev));
        }
        // In the mode, the knee's relative angle stays (v₂ − 1) times the pivot's.
        if a.abs() > 0.5 * eps {
            worst_ratio = worst_ratio.max(((j[1].angle / a) - (ratio - 1.0)).abs());
        }
        (t_prev, a_prev) = (t, a);
    }
    assert!(crossings.len() >= 2, "{crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let err = (measured - period).abs() / period;
    println!("compound pendulum: period {measured:.6} s against {period:.6} s (error {err:.2e}); mode ratio v2/v1 = {ratio:.5}, knee/pivot off by at most {worst_ratio:.2e}");
    assert!(err < 5e-3, "period {measured} against {period}");
    assert!(worst_ratio < 1e-2, "the swing left the normal mode: {worst_ratio}");
}

/// Largest |E − E₀| over `t_end` at step `dt`, and the largest hinge residual / bar length.
fn energy_drift(dt: f64, t_end: f64) -> (f64, f64) {
    let mut sim = pendulum(dt, 3.0, -1.0);
    let e0 = energy(&sim);
    let (mut worst, mut residual) = (0.0f64, 0.0f64);
    while sim.time() < t_end - 0.5 * dt {
        let t = sim.time() + dt;
        sim.step_toward(t).unwrap();
        worst = worst.max((energy(&sim) - e0).abs());
        residual = sim.joints().0.iter().map(|j| j.residual_length / L).fold(residual, f64::max);
    }
    (worst, residual)
}

#[test]
fn compound_pendulum_energy_error_is_second_order_and_hinges_hold() {
    // A large, chaotic-looking swing (3 rad/s and −1 rad/s): the energy is ½ m v² + ½ I ω² + m g y.
    let scale = M * G * L;
    let (e1, r1) = energy_drift(2e-3, 2.0);
    let (e2, r2) = energy_drift(1e-3, 2.0);
    println!("compound pendulum energy: max |ΔE|/(m g L) {:.3e} at dt = 2e-3, {:.3e} at dt = 1e-3 (ratio {:.2}); hinge residual / L {:.2e}, {:.2e}", e1 / scale, e2 / scale, e1 / e2, r1, r2);
    assert!(r1.max(r2) < 1e-8, "hinge residual {r1:e} {r2:e}");
    assert!(e1 / e2 >= 3.0, "energy error {e1:e} -> {e2:e} not second order");
}

/// The compound pendulum with a rotational spring–damper on the knee (c [N m s/rad], k [N m/rad]),
/// run for `t_end` at step `dt`: (E₀, the damper's Σ P dt, max |E₀ − E − Σ P dt|), E the bars'
/// kinetic and potential energy plus the spring's ½ k θ².
fn damped_knee(dt: f64, t_end: f64, c: f64, k: f64) -> (f64, f64, f64) {
    let mut sim = pendulum_with(dt, 3.0, -1.0, &format!("damping = {c}\nstiffness = {k}"));
    let e = |sim: &Simulation| energy(sim) + 0.5 * k * sim.joints().0[1].angle.powi(2);
    let e0 = e(&sim);
    let (mut absorbed, mut worst) = (0.0, 0.0f64);
    while sim.time() < t_end - 0.5 * dt {
        let t = sim.time() + dt;
        sim.step_toward(t).unwrap();
        let knee = &sim.joints().0[1];
        assert!(knee.damper_power >= 0.0, "{knee:?}");
        absorbed += knee.damper_power * dt;
        worst = worst.max((e0 - e(&sim) - absorbed).abs());
    }
    (e0, absorbed, worst)
}

/// No fluid: the energy the bars lose is the damper's Σ P dt. The damper is a soft row of the
/// implicit midpoint kick, so each kick takes exactly P dt of kinetic energy; what is left,
/// E₀ − E − Σ P dt, is the integrator's error (the spring's mid-step torque, the projection),
/// second order in dt.
#[test]
fn damped_hinge_absorbs_what_the_bars_lose_to_second_order() {
    let (c, k) = (0.2, 2.0);
    let (e0, w1, err1) = damped_knee(2e-3, 2.0, c, k);
    let (_, w2, err2) = damped_knee(1e-3, 2.0, c, k);
    // The energy above the bars hanging at rest (centres L/2 and 3L/2 below the pivot).
    let e0 = e0 + 2.0 * M * G * L;
    println!(
        "damped knee (c = {c} N m s/rad, k = {k} N m/rad, 2 s): E0 = {e0:.6} J above rest, damper took {w2:.6} J ({:.1}% of E0); \
         max |E0 − E − ∫P dt| = {err1:.3e} J at dt = 2e-3, {err2:.3e} J at dt = 1e-3 (ratio {:.2}; {:.2e} of ∫P dt)",
        100.0 * w2 / e0,
        err1 / err2,
        err2 / w2
    );
    assert!(w2 > 0.1 * e0, "the damper took only {w2} of {e0}");
    assert!((w1 / w2 - 1.0).abs() < 1e-3, "∫P dt {w1} against {w2}");
    assert!(err2 < 1e-4 * w2, "energy balance off by {err2:e} J");
    assert!(err1 / err2 >= 3.0, "balance error {err1:e} -> {err2:e} not second order");
}

#[test]
fn case_runs_and_check_lists_the_joints() {
    let mut sim = case("compound_pendulum_2d", &["simulation.end_time=0.1"]);
    let pipeline = sim.pipeline().join("\n");
    assert!(pipeline.contains("joint pivot: hinge upper at [0.0, 0.0] (to the world)"), "{pipeline}");
    assert!(pipeline.contains("joint knee: hinge upper–lower"), "{pipeline}");
    advance(&mut sim, 0.1);
    let j = sim.joints().0;
    assert_eq!(j.len(), 2);
    assert!(j[0].angle > 0.05 && j[0].residual_length < 1e-12, "{j:?}");
}

fn scene_error(text: &str) -> String {
    common::scene_error(text, "s.toml")
}

#[test]
fn bad_joints_name_their_key() {
    let base = std::fs::read_to_string(root().join("cases/compound_pendulum_2d.toml")).unwrap();
    let with = |extra: &str| format!("{base}\n{extra}");
    let cases = [
        ("[[joint]]\ntype = \"hinge\"\nbodies = [\"upper\", \"nobody\"]\nanchor = [0.0, -0.5]\n", "joint[2].bodies", "no [[body]] is named `nobody`"),
        ("[[joint]]\ntype = \"hinge\"\nbodies = [\"upper\", \"lower\"]\nanchor = [5.0, 0.0]\n", "joint[2].anchor", "more than one body size away"),
        ("[[joint]]\ntype = \"weld\"\nbodies = [\"upper\", \"lower\"]\nanchor = [0.0, -0.5]\ngait = { type = \"sinusoid\", amplitude = 0.1, period = 1.0 }\n", "joint[2].gait", "a weld has no free angle"),
        ("[[joint]]\nname = \"again\"\ntype = \"hinge\"\nbodies = [\"upper\"]\nanchor = [0.0, 0.0]\n", "joint[", "singular"),
        ("[[joint]]\ntype = \"hinge\"\nbodies = [\"upper\"]\nanchor = [0.0, 0.0]\ncolour = 1\n", "colour", "unknown field"),
        ("[[spring]]\nbodies = [\"lower\"]\npoints = [[0.0, -1.0]]\nstiffness = 10.0\n", "spring[0].points", "needs 2 points"),
        ("[[body]]\nname = \"held\"\nbox = { min = [1.0, 0.0], max = [1.2, 0.2] }\nmass = 1.0\nfixed_until = 0.5\n[[joint]]\ntype = \"hinge\"\nbodies = [\"held\"]\nanchor = [1.0, 0.0]\n", "joint[2].bodies", "neither end can move"),
    ];
    // Spring–damper keys go on the knee, the last table of the case.
    let knee = [
        ("damping = -1.0", "joint[1].damping", "must be ≥ 0"),
        ("stiffness = nan", "joint[1].stiffness", "must be ≥ 0"),
        ("rest_angle = 0.1", "joint[1].rest_angle", "needs stiffness"),
        ("damping = 1.0\ngait = { type = \"sinusoid\", amplitude = 0.1, period = 1.0 }", "joint[1].damping", "the gait prescribes"),
    ];
    let weld = "[[body]]\nname = \"tip\"\nbox = { min = [-0.02, -1.2], max = [0.02, -1.0] }\nmass = 1.0\n\
                [[joint]]\ntype = \"weld\"\nbodies = [\"lower\", \"tip\"]\nanchor = [0.0, -1.0]\ndamping = 1.0\n";
    let weld = [(weld, "joint[2].damping", "a weld has none")];
    for (extra, key, msg) in cases.into_iter().chain(knee).chain(weld) {
        let e = scene_error(&with(extra));
        assert!(e.contains(key) && e.contains(msg) && e.contains("s.toml:"), "{extra}\n→ {e}");
    }
    // 3D: a hinge needs its axis; a zero axis, a 2D hinge's axis and a 3D skin are refused.
    let ball = "[simulation]\ndimension = 3\ndx = 0.05\nend_time = 1.0\ndt = 1e-3\n[[body]]\nname = \"a\"\nsphere = { center = [0.0, 0.0, 0.0], radius = 0.2 }\nmass = 1.0\n\
                [[joint]]\ntype = \"hinge\"\nbodies = [\"a\"]\nanchor = [0.0, 0.0, 0.2]\n";
    let e3 = scene_error(ball);
    assert!(e3.contains("joint[0]") && e3.contains("a hinge in 3D needs axis = [x, y, z]"), "{e3}");
    let e0 = scene_error(&format!("{ball}axis = [0.0, 0.0, 0.0]\n"));
    assert!(e0.contains("joint[0].axis") && e0.contains("must not be zero"), "{e0}");
    let e2 = scene_error(&with("[[joint]]\ntype = \"hinge\"\nbodies = [\"lower\"]\nanchor = [0.0, -1.0]\naxis = [0.0, 1.0]\n"));
    assert!(e2.contains("joint[2].axis") && e2.contains("a 2D hinge turns about z"), "{e2}");
    let far = scene_error(&format!("{}axis = [1.0, 0.0, 0.0]\n", ball.replace("anchor = [0.0, 0.0, 0.2]", "anchor = [0.0, 0.0, 2.0]")));
    assert!(far.contains("joint[0].anchor") && far.contains("more than one body size away"), "{far}");
    let nodt = scene_error(&base.replace("dt = 1.0e-3\n", ""));
    assert!(nodt.contains("simulation.dt"), "{nodt}");
}

#[test]
fn a_gait_written_as_an_expression_in_t_drives_the_knee_as_the_sinusoid_does() {
    // The knee of the compound pendulum driven by φ = 0.3 sin 2πt, given as a sinusoid table and
    // as an expression: the expression's φ' comes from a central difference (1e-5 s), so the
    // two runs agree to that difference's error. Bad expressions are refused by key.
    let base = std::fs::read_to_string(root().join("cases/compound_pendulum_2d.toml")).unwrap();
    let run = |g: &str| {
        let mut sim = scene(&format!("{base}gait = {g}\n"), &["simulation.end_time=1.0"]);
        joint_history(&mut sim, 1000)
    };
    let (a, b) = (run(r#"{ type = "sinusoid", amplitude = 0.3, period = 1.0 }"#), run(r#"{ type = "expression", angle = "0.3*sin(2*pi*t)" }"#));
    let off = a.iter().zip(&b).map(|(p, q)| (p.0 - q.0).abs().max((p.1 - q.1).abs())).fold(0.0, f64::max);
    let knee_err = b.iter().enumerate().map(|(k, q)| (q.1 - 0.3 * (std::f64::consts::TAU * (k + 1) as f64 * 1e-3).sin()).abs()).fold(0.0, f64::max);
    println!("expression gait against the sinusoid: joint angles within {off:.2e} rad over 1 s; knee off its law by {knee_err:.1e} rad");
    assert!(off < 1e-8 && knee_err < 1e-10, "{off:e} {knee_err:e}");
    for (g, msg) in [
        (r#"{ type = "expression", angle = "0.1*x" }"#, "a gait is a function of time only"),
        (r#"{ type = "expression", angle = "sqrt(t - 0.5)" }"#, "is not finite at t = 0"),
        (r#"{ type = "expression", angle = "0.1*sin(" }"#, "cannot parse"),
    ] {
        let e = scene_error(&format!("{base}gait = {g}\n"));
        assert!(e.contains("joint[1].gait.angle") && e.contains(msg), "{g} → {e}");
    }
}

#[test]
fn scenes_without_joints_kick_bodies_alone() {
    let sim = case("floating_box_2d", &[]);
    let p = sim.pipeline().join("\n");
    assert!(p.contains("each kicked alone (no joints)"), "{p}");
    assert!(sim.joints().0.is_empty() && sim.joints().1.is_empty());
}

/// The swimmer of `cases/swimmer_2d.toml` (tests/common/swimmer.rs).
fn swim(a: f64, psi: f64) -> (f64, f64, f64) {
    common::swimmer::swim("swimmer_2d", a, psi)
}

#[test]
fn swimmer_swims_conserves_momentum_and_reverses_with_the_phase() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (dx_f, dy_f, mom_f) = swim(0.8, half_pi);
    let (dx_r, dy_r, mom_r) = swim(0.8, -half_pi);
    println!(
        "swimmer (A = 0.8 rad, 1 Hz, 2 periods): Δx = {dx_f:.5} m, Δy = {dy_f:.5} m at ψ = +π/2; Δx = {dx_r:.5} m, Δy = {dy_r:.5} m at ψ = −π/2; \
         max |P_fluid + P_bodies| / Σ|m v| = {mom_f:.2e}, {mom_r:.2e}"
    );
    // Swims: 2 periods move the centre of mass by more than 5% of the 0.6 m length, towards the
    // tail for ψ = +π/2 (−x), and the opposite phase swims the other way.
    assert!(dx_f < -0.03, "ψ = +π/2 moved {dx_f} m");
    assert!(dx_r > 0.03, "ψ = −π/2 moved {dx_r} m");
    assert!(((dx_f + dx_r) / (dx_f - dx_r)).abs() < 0.2, "not mirror images: {dx_f} against {dx_r}");
    // Periodic box, no gravity, internal joints: momentum stays zero to round-off.
    assert!(mom_f.max(mom_r) < 1e-10, "momentum {mom_f:e} {mom_r:e}");
}

/// Surface elevation at `x`: the mean of the three highest fluid particles within 1.5 dx, plus
/// dx/2, minus the still depth (as tests/bodies.rs measures the piston's waves).
fn elevation(sim: &Simulation, x: f64, dx: f64, depth: f64) -> f64 {
    let f = sim.frame();
    let mut ys: Vec<f64> = fluid_positions(&f).iter().filter(|p| (p[0] - x).abs() < 1.5 * dx).map(|p| p[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys[ys.len() - 3..].iter().sum::<f64>() / 3.0 + 0.5 * dx - depth
}

/// A flap wave maker (`cases/flap_wave_maker_2d.toml`): a paddle hinged to the world at the floor,
/// driven by a gait on the hinge, θ = A sin ωt. Its wet face moves by −y θ, a stroke
/// S = 2 d |A| at the still-water level, and linear theory (Biesel 1951; Dean & Dalrymple §6.2)
/// gives H/S = 4 (sinh kd / kd)(kd sinh kd − cosh kd + 1)/(sinh 2kd + 2kd), ω² = g k tanh kd.
/// H is twice the first-harmonic amplitude of the elevation at x = 1 m over t = 2-4 s, as for the
/// piston in tests/bodies.rs. The hinge holds the paddle on its gait to the projection tolerance.
#[test]
fn flap_wave_maker_follows_its_gait_and_makes_the_biesel_flap_height() {
    let (d, period, amp, dx) = (0.25, 1.0, -0.08f64, 0.0125);
    let stroke = 2.0 * d * amp.abs();
    let mut sim = case("flap_wave_maker_2d", &[]);
    let omega = std::f64::consts::TAU / period;
    let (mut worst, mut first, mut n, mut k) = (0.0f64, (0.0, 0.0), 0, 0);
    while sim.time() < 4.0 - 1e-9 {
        k += 1;
        let t = 0.02 * k as f64;
        advance(&mut sim, t);
        let j = &sim.joints().0[0];
        worst = worst.max((j.angle - amp * (omega * t).sin()).abs()).max(j.residual_length);
        if t > 2.0 + 1e-9 {
            let eta = elevation(&sim, 1.0, dx, d);
            first = (first.0 + eta * (omega * t).cos(), first.1 + eta * (omega * t).sin());
            n += 1;
        }
    }
    let h = 2.0 * 2.0 * (first.0 * first.0 + first.1 * first.1).sqrt() / n as f64;
    let mut kw = omega * omega / 9.81;
    for _ in 0..50 {
        let f = 9.81 * kw * (kw * d).tanh() - omega * omega;
        let df = 9.81 * ((kw * d).tanh() + kw * d / (kw * d).cosh().powi(2));
        kw -= f / df;
    }
    let kd = kw * d;
    let h_theory = stroke * 4.0 * (kd.sinh() / kd) * (kd * kd.sinh() - kd.cosh() + 1.0) / ((2.0 * kd).sinh() + 2.0 * kd);
    println!("flap: gait/hinge error {worst:.2e}; kd = {kd:.3}; H = {h:.4} m vs Biesel flap {h_theory:.4} m ({:+.1}%) from {n} samples", 100.0 * (h / h_theory - 1.0));
    assert!(worst < 1e-9, "the paddle left its gait or hinge by {worst:.3e}");
    assert!((h / h_theory - 1.0).abs() < 0.10, "H = {h:.4} m vs {h_theory:.4} m");
}

/// Small-amplitude theory (Taylor 1952; the scaling Kajtar & Monaghan fit) makes the mean speed of
/// an undulating swimmer grow as A². Over two periods at A = 0.4 and 0.6 rad the swimmer's
/// displacement ratio is within 15% of (0.6/0.4)² = 2.25. (At A = 0.8 against 0.4 this set-up
/// gave 4.76 against 4, +19%: the A² law is a small-amplitude law.)
#[test]
fn swimmer_speed_grows_as_the_amplitude_squared() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (small, _, _) = swim(0.4, half_pi);
    let (large, _, _) = swim(0.6, half_pi);
    let ratio = large / small;
    println!("swimmer: Δx over 2 periods {small:.5} m at A = 0.4, {large:.5} m at A = 0.6; ratio {ratio:.3} against 2.25 ({:+.1}%)", 100.0 * (ratio / 2.25 - 1.0));
    assert!((ratio / 2.25 - 1.0).abs() < 0.15, "ratio {ratio}");
}

/// The same law in the frequency, speed ∝ A² ω (Taylor 1952): the distance swum per gait period
/// does not depend on ω — at a fixed Reynolds number. By dimensional analysis, speed/(ωL) depends
/// only on A, ψ, the shape and Re = ωL²/ν (and the Mach number, small here), so with ν scaled
/// with ω the distance over two periods at 1.5 Hz must equal that at 1 Hz: asserted within 15%
/// (the Taylor-scaling tolerance). Measured +11.6% (the Mach number, c₀ being fixed, is 1.5×
/// higher too). At fixed ν (Re 1.5× higher) it was +36%: the small-amplitude law holds at fixed
/// Re, not across Re.
#[test]
fn swimmer_distance_per_period_does_not_depend_on_the_frequency_at_fixed_reynolds_number() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (slow, _, _) = common::swimmer::swim_at("swimmer_2d", 0.6, half_pi, 1.0, &[]);
    let (fast, _, _) = common::swimmer::swim_at("swimmer_2d", 0.6, half_pi, 1.5, &["fluid[0].viscosity=1.5e-3"]);
    let ratio = fast / slow;
    println!("swimmer at A = 0.6: Δx over 2 periods {slow:.5} m at 1 Hz, {fast:.5} m at 1.5 Hz (ν × 1.5); ratio {ratio:.3} against 1 ({:+.1}%)", 100.0 * (ratio - 1.0));
    assert!((ratio - 1.0).abs() < 0.15, "ratio {ratio}");
}

/// A scene of bodies in air with the given `[[body]]`/`[[joint]]`/`[[spring]]` tables.
fn in_air(dt: f64, gravity: f64, tables: &str) -> Simulation {
    scene(&format!("[simulation]\ndimension = 2\ndx = 0.02\nend_time = 10.0\ndt = {dt}\ngravity = [0.0, -{gravity}]\ndomain = {{ min = [-3.0, -3.0], max = [3.0, 3.0] }}\n{tables}"), &[])
}

#[test]
fn slider_weld_and_spring_scenes_follow_their_mechanics() {
    // A block on a frictionless slider to the world inclined 30° below +x: it slides with
    // g sin 30° along the axis, s = ½ g sin(α) t², and does not turn.
    let block = "[[body]]\nname = \"block\"\nbox = { min = [-0.1, -0.05], max = [0.1, 0.05] }\nmass = 2.0\n";
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let slider = format!("{block}[[joint]]\nname = \"rail\"\ntype = \"slider\"\nbodies = [\"block\"]\nanchor = [0.0, 0.0]\naxis = [{c}, {}]\n", -s);
    let mut sim = in_air(1e-3, G, &slider);
    advance(&mut sim, 0.5);
    let b = &sim.bodies()[0];
    let along = b.position[0] * c - b.position[1] * s;
    let across = b.position[0] * s + b.position[1] * c;
    let expect = 0.5 * G * s * 0.25;
    println!("slider: {along:.9} m along the rail against {expect:.9} m; {across:.2e} m off it; angle {:.2e}", b.angle);
    assert!((along / expect - 1.0).abs() < 1e-9 && across.abs() < 1e-12 && b.angle.abs() < 1e-12);
    // Two bars welded into an L, one of them spun at the start, turn freely as one rigid body.
    let weld = "[[body]]\nname = \"a\"\nbox = { min = [0.0, 0.0], max = [0.4, 0.04] }\nmass = 1.0\nangular_velocity = 2.0\n\
                [[body]]\nname = \"b\"\nbox = { min = [0.0, 0.04], max = [0.04, 0.3] }\nmass = 0.5\n\
                [[joint]]\nname = \"corner\"\ntype = \"weld\"\nbodies = [\"a\", \"b\"]\nanchor = [0.02, 0.04]\n";
    let mut sim = in_air(1e-3, 0.0, weld);
    advance(&mut sim, 1.0);
    let j = &sim.joints().0[0];
    let bodies = sim.bodies();
    println!("weld: relative angle {:.2e} rad after the L turned {:.3} rad; residual {:.2e}", j.angle, bodies[0].angle, j.residual_length);
    assert!(j.angle.abs() < 1e-10 && j.residual_length < 1e-10 && bodies[0].angle.abs() > 0.5);
    // A 2 kg block on a spring (k = 50 N/m) to a world point, no gravity, started 0.1 m from rest
    // length: it oscillates with T = 2π √(m/k).
    let spring = format!("{block}velocity = [0.0, 0.0]\n[[spring]]\nname = \"s\"\nbodies = [\"block\"]\npoints = [[0.1, 0.0], [1.0, 0.0]]\nrest_length = 1.0\nstiffness = 50.0\n");
    let mut sim = in_air(1e-3, 0.0, &spring);
    let period = std::f64::consts::TAU * (2.0f64 / 50.0).sqrt();
    let (mut last, mut crossings) = (sim.joints().1[0].extension, Vec::new());
    while sim.time() < 3.5 * period {
        let t = sim.time() + 1e-3;
        sim.step_toward(t).unwrap();
        let e = sim.joints().1[0].extension;
        if last < 0.0 && e >= 0.0 {
            crossings.push(sim.time() - 1e-3 * e / (e - last));
        }
        last = e;
    }
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    println!("spring: period {measured:.6} s against 2π√(m/k) = {period:.6} s");
    assert!((measured / period - 1.0).abs() < 1e-3, "{measured} {period}");
}

/// Kinetic + potential energy of the free bodies [J per metre]: ½ m v² + ½ I ω² + m g y, I of a
/// `w` × `h` box.
fn box_energy(sim: &Simulation, w: f64, h: f64) -> f64 {
    sim.bodies()
        .iter()
        .filter(|b| b.motion == "free")
        .map(|b| {
            let v2: f64 = b.velocity.iter().map(|x| x * x).sum();
            0.5 * b.mass * v2 + 0.5 * b.mass * (w * w + h * h) / 12.0 * b.angular_velocity[2].powi(2) + b.mass * G * b.position[1]
        })
        .sum()
}

/// An energy budget over a run [J per metre]: the work the piston did on the fluid, the changes
/// of the fluid's energy (kinetic + potential + Tait internal, diagnostics) and of the bodies',
/// and the energy the hinge damper absorbed, Σ P dt. `scheme` is what is left: the scheme's own
/// dissipation (artificial viscosity, density diffusion, viscosity, walls).
#[derive(Debug, Default, Clone, Copy)]
struct Budget {
    piston: f64,
    fluid: f64,
    bodies: f64,
    damper: f64,
}

impl Budget {
    fn scheme(&self) -> f64 {
        self.piston - self.fluid - self.bodies - self.damper
    }
}

/// Run `sim` (a raft of two `w` × `h` boxes, bodies 1 and 2; body 0 a piston moving as
/// (S/2) sin ωt, or at rest if `stroke` is 0) to `t_end`, sampling the hinge angle every 0.02 s
/// into `angles` (time, angle); returns the energy budget.
fn raft_budget(sim: &mut Simulation, t_end: f64, stroke: f64, omega: f64, w: f64, h: f64, angles: &mut Vec<(f64, f64)>) -> Budget {
    let (f0, b0) = (sim.diagnostics().total, box_energy(sim, w, h));
    let mut out = Budget::default();
    let mut k = 0;
    while sim.time() < t_end - 1e-9 {
        k += 1;
        let t_sample = (0.02 * k as f64).min(t_end);
        while sim.time() < t_sample * (1.0 - 1e-12) {
            let t0 = sim.time();
            sim.step_toward(t_sample).unwrap_or_else(|e| panic!("{e}"));
            let dt = sim.time() - t0;
            // The piston's force on the fluid is minus the fluid's on it; its velocity at mid-step.
            let piston_v = 0.5 * stroke * omega * (omega * (t0 + 0.5 * dt)).cos();
            out.piston -= sim.bodies()[0].force[0] * piston_v * dt;
            out.damper += sim.joints().0[0].damper_power * dt;
        }
        angles.push((sim.time(), sim.joints().0[0].angle));
    }
    out.fluid = sim.diagnostics().total - f0;
    out.bodies = box_energy(sim, w, h) - b0;
    out
}

/// `cases/raft_2d.toml`: two floating boxes hinged with a damper (c = 1 N m s/rad) in the piston
/// flume (H = 0.0465 m by Biesel, wavelength λ = 1.30 m, kℓ = 1.45 for each 0.3 m half). A raft
/// whose halves lie along the surface pitches against itself by Δθ = (η(x₂) − 2η(x₁) + η(x₀))/ℓ,
/// amplitude 2a(1 − cos kℓ)/ℓ = 0.137 rad (a = H/2). Over t = 2-4 s (waves at the raft, before
/// the far wall's reflection returns) the hinge angle's first harmonic at the wave frequency is
/// measured, and the energy budget closed: the piston's work = Δ(fluid) + Δ(bodies) + damper +
/// the scheme's dissipation, which must be positive and below the measured share (below).
#[test]
fn raft_follows_the_waves_and_its_damper_takes_a_share_of_the_piston_work() {
    let (stroke, period, depth, l, h) = (0.04, 1.0, 0.25, 0.3, 0.1);
    let omega = std::f64::consts::TAU / period;
    let mut kw = omega * omega / G;
    for _ in 0..50 {
        kw -= (G * kw * (kw * depth).tanh() - omega * omega) / (G * ((kw * depth).tanh() + kw * depth / (kw * depth).cosh().powi(2)));
    }
    let kd = kw * depth;
    let height = stroke * 2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd);
    let follow = height * (1.0 - (kw * l).cos()) / l;
    let mut sim = case("raft_2d", &[]);
    let mut angles = Vec::new();
    let early = raft_budget(&mut sim, 2.0, stroke, omega, l, h, &mut angles);
    let late = raft_budget(&mut sim, 4.0, stroke, omega, l, h, &mut angles);
    let window: Vec<(f64, f64)> = angles.iter().copied().filter(|(t, _)| *t > 2.0 + 1e-9).collect();
    let n = window.len() as f64;
    let mean = window.iter().map(|x| x.1).sum::<f64>() / n;
    let (c1, s1) = window.iter().fold((0.0, 0.0), |(c, s), (t, a)| (c + (a - mean) * (omega * t).cos(), s + (a - mean) * (omega * t).sin()));
    let amp = 2.0 * c1.hypot(s1) / n;
    let rms = (window.iter().map(|x| (x.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
    let share = amp / (std::f64::consts::SQRT_2 * rms);
    let total = Budget { piston: early.piston + late.piston, fluid: early.fluid + late.fluid, bodies: early.bodies + late.bodies, damper: early.damper + late.damper };
    let cg = 0.5 * omega / kw * (1.0 + 2.0 * kd / (2.0 * kd).sinh());
    let flux = 0.125 * 1000.0 * G * height * height * cg;
    println!(
        "raft: hinge angle first harmonic {amp:.4} rad at T = {period} s ({:.0}% of the wave-following {follow:.4} rad; {:.0}% of the rms as that harmonic), mean {mean:+.4} rad; \
         damper mean power over t = 2-4 s {:.4} W/m ({:.0}% of the Biesel incident flux {flux:.3} W/m)",
        100.0 * amp / follow,
        100.0 * share,
        late.damper / 2.0,
        100.0 * late.damper / 2.0 / flux
    );
    for (name, b) in [("0-2 s", early), ("2-4 s", late), ("0-4 s", total)] {
        println!(
            "raft budget {name}: piston work {:.4} J = fluid {:+.4} + bodies {:+.4} + damper {:.4} + scheme dissipation {:.4} ({:.1}% of the piston work; damper {:.1}%)",
            b.piston,
            b.fluid,
            b.bodies,
            b.damper,
            b.scheme(),
            100.0 * b.scheme() / b.piston,
            100.0 * b.damper / b.piston
        );
    }
    assert!(amp > 0.5 * follow, "the raft does not follow the waves: {amp} rad against {follow} rad");
    assert!(share > 0.9, "the hinge angle is not at the wave period: {share}");
    assert!(late.damper > 0.0 && total.damper > 0.0);
    assert!(total.scheme() > 0.0 && total.scheme() < 0.5 * total.piston, "{total:?}");
}

/// The raft of `cases/raft_2d.toml` in still water (the piston at rest, a 1.5 m tank round the
/// raft with `adami2012` walls, no artificial viscosity, density diffusion kept), driven from rest
/// by a rotational spring at the hinge (k = 50 N m/rad, rest angle 0.2 rad: ½ k θ₀² = 1 J), with
/// damper `c` [N m s/rad] (0: none), for `t_end`. Returns, over the run, the change of the total
/// energy E = fluid (kinetic + potential + Tait internal) + bodies (kinetic + potential) + the
/// spring's ½ k (θ − θ₀)², its largest |E − E₀| on the way, and the damper's Σ P dt.
fn raft_release(c: f64, t_end: f64) -> (f64, f64, f64) {
    let (k, rest) = (50.0, 0.2);
    let c = format!("joint[0].damping={c}");
    let o = [
        "body[0].motion.amplitude=[0.0, 0.0]",
        "fill[0].box.min=[0.75, 0.0]",
        "fill[0].box.max=[2.25, 0.25]",
        "boundary[0].box.min=[0.75, 0.0]",
        "boundary[0].box.max=[2.25, 0.6]",
        "boundary[0].open=[\"top\"]",
        "boundary[0].model=adami2012",
        "simulation.artificial_viscosity=0.0",
        "joint[0].stiffness=50.0",
        "joint[0].rest_angle=0.2",
        c.as_str(),
    ];
    let mut sim = case("raft_2d", &o);
    let energy = |sim: &Simulation| sim.diagnostics().total + box_energy(sim, 0.3, 0.1) + 0.5 * k * (sim.joints().0[0].angle - rest).powi(2);
    let e0 = energy(&sim);
    let (mut absorbed, mut worst) = (0.0, 0.0f64);
    let mut n = 0;
    while sim.time() < t_end - 1e-9 {
        let t0 = sim.time();
        sim.step_toward(t_end).unwrap_or_else(|e| panic!("{e}"));
        absorbed += sim.joints().0[0].damper_power * (sim.time() - t0);
        n += 1;
        if n % 20 == 0 {
            worst = worst.max((energy(&sim) - e0).abs());
        }
    }
    (energy(&sim) - e0, worst, absorbed)
}

/// Energy conservation between fluid, bodies and damper without artificial viscosity: the raft
/// released by its hinge spring in still water, with and without the damper. Without it the total
/// energy changes only by the scheme's error (density diffusion, walls, time stepping); with it,
/// by that error minus the damper's Σ P dt.
#[test]
fn raft_released_in_still_water_loses_what_its_damper_absorbs() {
    let t_end = 1.0;
    let (free, free_worst, none) = raft_release(0.0, t_end);
    let (damped, damped_worst, absorbed) = raft_release(5.0, t_end);
    let spring = 0.5 * 50.0 * 0.2f64.powi(2);
    println!(
        "raft release (spring energy {spring:.3} J at t = 0, {t_end} s): no damper: ΔE = {free:+.4e} J (largest |ΔE| {free_worst:.3e} J); \
         c = 5: ΔE = {damped:+.4e} J (largest {damped_worst:.3e} J), damper absorbed {absorbed:.4e} J ({:.0}% of the spring's energy); \
         −ΔE − damper = {:+.3e} J ({:.1}% of the damper's)",
        100.0 * absorbed / spring,
        -damped - absorbed,
        100.0 * (-damped - absorbed) / absorbed
    );
    assert!(none == 0.0);
    assert!(absorbed > 0.5 * spring, "the damper took {absorbed} of {spring} J");
    // The scheme's own error is what the undamped run shows: the balance must hold within twice
    // its largest excursion (measured: 0.13 J of the 1 J, against 0.12 J here at t = 1.5 s from
    // the frames), and that bound must be tight enough to see a damper power off by a third.
    let tol = 2.0 * free_worst;
    assert!(tol < absorbed / 3.0, "the scheme's error {free_worst} J is too large to check the damper's {absorbed} J");
    assert!((-damped - absorbed).abs() < tol, "lost {} J, the damper absorbed {absorbed} J (tolerance {tol} J)", -damped);
}

/// Issue 14 item 7, stiff springs: an explicit spring is stable only for ω dt < 2 (ω² = k w, w
/// the ends' inverse effective mass; dampers of `[[spring]]`: c w dt < 2). A fixed step past that
/// is refused at assembly naming the spring (or hinge) and the quantity; an adaptive step keeps
/// a quarter of it (`DtLimit::Spring`), so a very stiff hinge spring in water stays stable.
#[test]
fn too_stiff_springs_are_refused_or_limit_the_step() {
    let block = "[[body]]\nname = \"block\"\nbox = { min = [-0.1, -0.05], max = [0.1, 0.05] }\nmass = 2.0\n";
    let text = |dt: f64, tables: &str| format!("[simulation]\ndimension = 2\ndx = 0.02\nend_time = 0.1\ndt = {dt}\ngravity = [0.0, 0.0]\ndomain = {{ min = [-3.0, -3.0], max = [3.0, 3.0] }}\n{block}{tables}");
    // ω ≤ √(k (1/m + |arm|²/I)) = √(1e7 × 1.7) = 4123 1/s: unstable at dt = 1e-3, refused.
    let spring = "[[spring]]\nname = \"stiff\"\nbodies = [\"block\"]\npoints = [[0.1, 0.0], [1.0, 0.0]]\nstiffness = 1.0e7\n";
    let e = scene_error(&text(1e-3, spring));
    assert!(e.contains("s.toml:") && e.contains("spring[0].stiffness") && e.contains("`stiff` is too stiff"), "{e}");
    // Its damper alone: c w = 1e4 × 1.7 1/s.
    let e = scene_error(&text(1e-3, &spring.replace("stiffness = 1.0e7", "stiffness = 1.0\ndamping = 1.0e4")));
    assert!(e.contains("spring[0].damping"), "{e}");
    // A hinge's rotational spring to the world: ω = √(k/I).
    let hinge = "[[joint]]\nname = \"pin\"\ntype = \"hinge\"\nbodies = [\"block\"]\nanchor = [0.0, 0.0]\nstiffness = 1.0e5\n";
    let e = scene_error(&text(1e-3, hinge));
    assert!(e.contains("joint[0].stiffness") && e.contains("`pin` is too stiff"), "{e}");
    // Below the limit it runs, and the spring oscillates at ω: 2 kg on k = 1e5 N/m through its
    // centre line (no arm: ω = 223.6 1/s), dt = 1e-3 (ω dt = 0.22).
    let soft = spring.replace("stiffness = 1.0e7", "stiffness = 1.0e5\nrest_length = 0.91");
    let mut sim = scene(&text(1e-3, &soft), &[]);
    advance(&mut sim, 0.1);
    assert!(sim.joints().1[0].extension.abs() < 0.011, "{:?}", sim.joints().1);
    // Adaptive, in water: the raft's hinge with k = 1e7 N m/rad (ω = √(k (1/I_a + 1/I_b)) = 12650
    // 1/s, i.e. ω dt = 4.5 at the acoustic step 3.6e-4 s of dx = 0.025): the step drops to
    // ½/ω = 4.0e-5 s and the hinge stays stable (its spring energy bounded).
    let mut sim = case("raft_2d", &["simulation.dx=0.025", "simulation.end_time=0.05", "joint[0].stiffness=1.0e7", "joint[0].damping=0.0"]);
    let inertia: f64 = 15.0 * (0.09 + 0.01) / 12.0;
    let omega = (1.0e7 * 2.0 / inertia).sqrt();
    let mut worst = 0.0f64;
    while sim.time() < 0.05 - 1e-12 {
        sim.step_toward(0.05).unwrap_or_else(|e| panic!("{e}"));
        let dt = sim.diagnostics().dt;
        assert!(dt <= 0.5 / omega * (1.0 + 1e-9), "dt {dt} above the spring limit {}", 0.5 / omega);
        worst = worst.max(sim.joints().0[0].angle.abs());
    }
    println!("stiff hinge spring in water: ω = {omega:.0} 1/s, dt = {:.3e} s (ω dt = {:.3}), largest |angle| {worst:.2e} rad over 0.05 s", 0.5 / omega, 0.5);
    assert!(worst < 1e-3, "the stiff hinge moved {worst} rad");
}

/// Time reversibility of the coupled step (Kajtar & Monaghan 2008: their integrator "is reversible
/// without viscosity"): the swimmer with ν = 0, no density diffusion, boundary-force bodies (a
/// force of positions only; the pressure coupling's wall acceleration comes from the last kick,
/// which a reversed step does not retrace) and no joint projection, run 400 steps of dt forward
/// and then 400 steps of −dt, returns to its start: every fluid particle and body to within
/// round-off growth (asserted 1e-9 m; 0.01 m is dx), while the gait has moved the bodies by
/// centimetres. Measured: 3.1e-15 m (particles), 1.7e-15 (bodies) after the bodies moved 2.0 cm;
/// with the projection on, 5.0e-9 m (the projection's corrections are not retraced).
#[test]
fn swimmer_without_dissipation_retraces_its_path_when_stepped_backwards() {
    let (dt, n) = (4e-4, 400);
    let mut o: Vec<String> = ["fluid[0].viscosity=0", "simulation.density_diffusion.delta=0", "simulation.joint_projection=false", "simulation.dt=0.0004"].map(String::from).to_vec();
    o.extend((0..3).map(|b| format!("body[{b}].coupling=boundary_force")));
    let o: Vec<&str> = o.iter().map(|s| s.as_str()).collect();
    let mut sim = case("swimmer_2d", &o);
    let (x0, b0) = (sim.frame().position.clone(), sim.bodies());
    for _ in 0..n {
        sim.step_by(dt).unwrap();
    }
    let moved = sim.bodies().iter().zip(&b0).map(|(b, s)| (b.position[0] - s.position[0]).hypot(b.position[1] - s.position[1])).fold(0.0, f64::max);
    let fluid_moved = sim.frame().position.iter().zip(&x0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    for _ in 0..n {
        sim.step_by(-dt).unwrap();
    }
    let back = sim.frame().position.iter().zip(&x0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let bodies_back = sim.bodies().iter().zip(&b0).map(|(b, s)| (b.position[0] - s.position[0]).hypot(b.position[1] - s.position[1]).max((b.angle - s.angle).abs())).fold(0.0, f64::max);
    println!("reversal: after {n} steps of {dt} s the bodies moved {moved:.3e} m (fluid up to {fluid_moved:.3e} m); {n} steps back: particles within {back:.2e} m, bodies {bodies_back:.2e} m/rad; t = {:.2e} s", sim.time());
    assert!(moved > 0.005, "the gait should move the bodies: {moved}");
    assert!(sim.time().abs() < 1e-12);
    assert!(back < 1e-9 && bodies_back < 1e-9, "particles {back:e}, bodies {bodies_back:e}");
}
