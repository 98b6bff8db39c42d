//! Boundary force particles along arbitrary geometry: fluid thrown at a slanted polyline wall and a
//! circular obstacle at 3 m/s never crosses them; a 3D triangle-mesh box holds falling water; fluid
//! with no wall under it leaves the domain and the guard stops the run naming the particle.

mod common;
use common::*;

const SLOPE: &str = r#"
[simulation]
dimension = 2
dx = 0.01
end_time = 0.4
gravity = [0.0, -9.81]
artificial_viscosity = 0.05
domain = { min = [-0.5, -0.5], max = [1.5, 4.0] }
cfl = 0.2                   # the 4 m/s impacts take the density error to 9.9% at 0.2 and past the
                            # 10% guard at 0.3-0.4 (the default): an impact scene needs the smaller step

[[fluid]]
name = "water"
density = 1000.0
reference_speed = 8.0       # impacts at ~4 m/s: water hammer Δρ/ρ ≈ v/c0

[[fill]]
box = { min = [0.1, 0.4], max = [0.3, 0.6] }
velocity = [3.0, -1.0]

[[boundary]]
model = "force_particles"
polyline = [[0.0, 3.0], [0.0, 0.2], [1.0, 0.0], [1.0, 3.0]]

[[boundary]]
model = "force_particles"
circle = { center = [0.55, 0.45], radius = 0.08 }
"#;

/// Height of the slanted floor y = 0.2 - 0.2 x under x.
fn floor(x: f64) -> f64 {
    0.2 - 0.2 * x
}

#[test]
fn fluid_never_crosses_polyline_or_circle_walls() {
    let mut sim = scene(SLOPE, &[]);
    for k in 1..=8 {
        advance(&mut sim, 0.05 * k as f64);
        let f = sim.frame();
        for p in fluid_positions(&f) {
            assert!(p[0] > 0.0 && p[0] < 1.0, "crossed a side wall at t = {}: {p:?}", sim.time());
            assert!(p[1] > floor(p[0]), "crossed the slanted floor at t = {}: {p:?}", sim.time());
            let d = ((p[0] - 0.55).powi(2) + (p[1] - 0.45).powi(2)).sqrt();
            assert!(d > 0.08, "entered the circle at t = {}: {p:?}", sim.time());
        }
    }
}

#[test]
fn mesh_box_holds_falling_water_in_3d() {
    let dir = std::env::temp_dir().join(format!("sph-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // An open-topped unit box (5 faces, 10 triangles) as OBJ, scaled to 0.2 m.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               f 1 2 3 4\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::fs::write(dir.join("box.obj"), obj).unwrap();
    let text = r#"
[simulation]
dimension = 3
dx = 0.02
end_time = 0.2
gravity = [0.0, 0.0, -9.81]
artificial_viscosity = 0.05

[[fluid]]
name = "water"
density = 1000.0
reference_speed = 3.0

[[fill]]
box = { min = [0.02, 0.02, 0.06], max = [0.12, 0.12, 0.16] }

[[boundary]]
mesh = { file = "box.obj", scale = 0.2 }
offset = 0.0
"#;
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let mut sim = sph_core::Simulation::from_toml_file(&path, &[]).unwrap();
    assert!(sim.count(sph_core::Kind::Boundary) > 2000, "mesh sampled at dx/3");
    advance(&mut sim, 0.2);
    for p in fluid_positions(&sim.frame()) {
        assert!(p.iter().take(2).all(|&c| c > 0.0 && c < 0.2) && p[2] > 0.0, "left the mesh box: {p:?}");
    }
}

#[test]
fn fluid_leaving_the_domain_stops_the_run_with_a_named_particle() {
    // The same scene without its floor: the water falls out of the domain.
    let text = SLOPE.replace("polyline = [[0.0, 3.0], [0.0, 0.2], [1.0, 0.0], [1.0, 3.0]]", "polyline = [[0.0, 1.0], [0.0, 0.9]]");
    let mut sim = scene(&text, &["simulation.end_time=2.0"]);
    let err = loop {
        match sim.step_toward(2.0) {
            Ok(_) if sim.time() < 2.0 => continue,
            Ok(_) => panic!("the water should have left the domain"),
            Err(e) => break e,
        }
    };
    assert_eq!(err.quantity, "outside_domain", "{err}");
    assert!(err.step > 0 && err.time > 0.0);
    assert!(err.to_string().contains(&format!("particle {}", err.particle)));
}
