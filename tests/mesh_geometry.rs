//! Geometry from CAD files in 3D (cases/cad_tank_3d.toml): a fill inside a closed ASCII STL mesh,
//! a wall column from a binary STL (wall-particle layers along the mesh) and a floating body from
//! an OBJ file (scaled, turned and placed by the mesh keys; mass properties from the mesh).

mod common;
use common::*;
use sph_core::{Frame, Simulation};

const DX: f64 = 0.025;

/// cases/cad_tank_3d.toml at dx = 0.025 with text replacements (relative mesh paths still resolve
/// against cases/).
fn variant(replace: &[(&str, &str)], overrides: &[&str]) -> Simulation {
    let path = root().join("cases/cad_tank_3d.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in replace {
        assert!(text.contains(from), "`{from}` is not in the case");
        text = text.replace(from, to);
    }
    let mut o: Vec<String> = vec![format!("simulation.dx={DX}")];
    o.extend(overrides.iter().map(|s| s.to_string()));
    Simulation::from_toml_str(&text, path.to_str().unwrap(), &o).unwrap_or_else(|e| panic!("{e}"))
}

const WATER_MESH: &str = r#"mesh = { file = "geometry/water.stl" }"#;
const WATER_BOX: &str = "box = { min = [0.0, 0.0, 0.0], max = [1.0, 0.5, 0.3] }";

/// Positions of the particles of `kind` (0 fluid), sorted, in units of dx/1000 (exact compare).
fn lattice(f: &Frame, kind: u8) -> Vec<[i64; 3]> {
    let mut v: Vec<[i64; 3]> = (0..f.len()).filter(|&i| f.kind[i] == kind).map(|i| [0, 1, 2].map(|a| (f.position[3 * i + a] / DX * 1000.0).round() as i64)).collect();
    v.sort();
    v
}

/// The mesh fill holds exactly the lattice points of the same block as a box fill; the column (a
/// closed binary STL, wall particles inside it) and the cube are clear of water.
#[test]
fn a_mesh_fill_is_the_box_fill_and_the_obstacles_are_clear_of_water() {
    let mesh = variant(&[], &[]).frame();
    let boxed = variant(&[(WATER_MESH, WATER_BOX)], &[]).frame();
    let (a, b) = (lattice(&mesh, 0), lattice(&boxed, 0));
    println!("fluid particles: mesh fill {}, box fill {}", a.len(), b.len());
    assert_eq!(a, b, "the STL fill and the box fill differ");
    // Octagonal column, circumradius 0.06 m at (0.7, 0.25): no fluid inside it, its wall particles
    // inside (and none outside) the octagon, filling its shell.
    let (inner, outer) = (0.06 * (std::f64::consts::PI / 8.0).cos(), 0.06);
    let pos = fluid_positions(&mesh);
    let r = |p: &[f64]| (p[0] - 0.7).hypot(p[1] - 0.25);
    assert_eq!(pos.iter().filter(|p| r(p) < inner).count(), 0, "fluid inside the column");
    let col: Vec<&[f64]> = (0..mesh.len()).filter(|&i| mesh.kind[i] != 0).map(|i| &mesh.position[3 * i..3 * i + 3]).filter(|p| r(p) < 0.1 && p[2] > 0.0).collect();
    assert!(!col.is_empty() && col.iter().all(|p| r(p) < outer && p[2] < 0.45), "column wall particles outside the column");
    // The cube, turned 45° about z: |x − 0.3| + |y − 0.25| < a/√2 (a = 0.2) above z = 0.2.
    let in_cube = pos.iter().filter(|p| ((p[0] - 0.3).abs() + (p[1] - 0.25).abs()) < 0.1 * 2f64.sqrt() && p[2] > 0.2).count();
    assert_eq!(in_cube, 0, "{in_cube} fluid particles start inside the cube");
}

/// A body from a mesh is the body of the same shape given as a box: the same solid particles, mass
/// and inertia (the unturned cube's OBJ against `box`), so the same motion: after the hold and
/// 0.05 s afloat both cubes are at the same place to 1e-9 m (round-off: the mesh's inertia comes
/// from tetrahedron sums, the box's from its formula).
#[test]
fn a_mesh_body_moves_as_the_same_box_body() {
    let turned = "rotation = [0.0, 0.0, 45.0], ";
    let mesh_body = r#"mesh = { file = "geometry/buoy.obj", scale = 0.2, offset = [0.3, 0.25, 0.3] }"#;
    let full = format!(r#"mesh = {{ file = "geometry/buoy.obj", scale = 0.2, {turned}offset = [0.3, 0.25, 0.3] }}"#);
    let box_body = "box = { min = [0.2, 0.15, 0.2], max = [0.4, 0.35, 0.4] }";
    let o = ["body[0].fixed_until=0.02"];
    let mut a = variant(&[(&full, mesh_body)], &o);
    let mut b = variant(&[(&full, box_body)], &o);
    assert_eq!(lattice(&a.frame(), 2), lattice(&b.frame(), 2), "solid particles differ");
    let (ba, bb) = (a.bodies().remove(0), b.bodies().remove(0));
    assert_eq!(ba.mass, bb.mass);
    advance(&mut a, 0.07);
    advance(&mut b, 0.07);
    let (ba, bb) = (a.bodies().remove(0), b.bodies().remove(0));
    let d = (0..3).map(|k| (ba.position[k] - bb.position[k]).abs()).fold(0.0, f64::max);
    println!("mesh cube {:?} vs box cube {:?}: {d:.2e} m apart; velocity {:?}", ba.position, bb.position, ba.velocity);
    assert!(ba.velocity.iter().any(|v| v.abs() > 1e-6), "the cube did not move after its hold");
    assert!(d < 1e-9, "{d:.3e} m apart");
}

/// The held cube (turned 45°, half under water) carries its buoyancy, ρ g a² d (Archimedes, a =
/// 0.2 m, d = 0.1 m: 39.2 N) within 5% (measured −3.8% at dx = 0.025, the cube 8 dx wide, steady
/// from t = 0.1 s to 1.2 s of hold; −2.5% before the tank's dry wall particles left the pressure
/// term; the 2D held-body tests reach 0.6% at finer resolution, tests/bodies.rs). Once let go it
/// floats at the draft that force implies and stays upright: the deficit δF puts the discrete
/// equilibrium δz = δF/(ρ g a²) deeper (0.15 dx), and the release from the held draft oscillates
/// about it, so the cube sinks, by at most the undamped swing 2 δz (+0.05 dx for the held force's
/// noise) over 0.3 s (measured 0.224 dx, radiation damps the swing), and tilts less than 2°
/// (measured 0.05°); the elevation gauge (3D) reads the still water level.
#[test]
fn the_cad_tank_holds_the_buoy_at_its_draft() {
    let mut sim = variant(&[], &["simulation.end_time=0.6"]);
    let archimedes = 1000.0 * 9.81 * 0.2 * 0.2 * 0.1;
    let (mut sum, mut n) = (0.0, 0);
    let mut t = 0.0;
    while t < 0.3 - 1e-9 {
        t += 0.01;
        advance(&mut sim, t);
        if t > 0.2 {
            sum += sim.bodies()[0].force[2];
            n += 1;
        }
    }
    let held = sum / n as f64;
    let z0 = sim.bodies()[0].position[2];
    let (mut dz, mut lo, mut tilt) = (0.0f64, 0.0f64, 0.0f64);
    while t < 0.6 - 1e-9 {
        t += 0.01;
        advance(&mut sim, t);
        let b = sim.bodies().remove(0);
        dz = dz.max((b.position[2] - z0).abs());
        lo = lo.min(b.position[2] - z0);
        // Tilt: the angle between the body's z axis and the world's.
        let [_, x, y, _] = b.orientation;
        tilt = tilt.max((1.0 - 2.0 * (x * x + y * y)).clamp(-1.0, 1.0).acos().to_degrees());
    }
    let elev = sim.sample_gauges()[0][0];
    // The equilibrium's offset below the held draft (negative: the cube floats higher).
    let offset = (archimedes - held) / (1000.0 * 9.81 * 0.2 * 0.2);
    println!("held force {held:.4} N vs ρga²d {archimedes:.4} N ({:+.2}%): equilibrium {:.3} dx below the held draft; afloat 0.3 s: |Δz| ≤ {:.3} dx (lowest {:.3} dx), tilt ≤ {tilt:.3}°; elevation at (0.5, 0.25) {elev:.4} m", 100.0 * (held / archimedes - 1.0), offset / DX, dz / DX, lo / DX);
    assert!((held / archimedes - 1.0).abs() < 0.05, "held force {held} N vs {archimedes} N");
    assert!(dz < 2.0 * offset.abs() + 0.05 * DX, "the cube left its draft by {dz} m, more than twice the equilibrium offset {offset} m");
    assert!(offset <= 0.0 || -lo > 0.5 * offset, "held force below Archimedes but the cube did not sink (lowest {lo} m)");
    assert!(tilt < 2.0, "the cube tilted by {tilt}°");
    // The 3D wave gauge between cube and column reads the still-water level, 0.3 m, within dx/4
    // (measured 0.3015 m).
    assert!((elev - 0.3).abs() < 0.25 * DX, "elevation gauge {elev} m vs 0.3 m");
}

/// A mesh with a hole cannot be a fill or a body (exit 2 from `sph`, naming the key and the edge);
/// as a wall of force particles it is fine.
#[test]
fn open_meshes_are_refused_for_fills_and_bodies() {
    let dir = std::env::temp_dir().join(format!("sph_open_mesh_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The unit cube without its top face (two triangles).
    let obj: String = std::fs::read_to_string(root().join("cases/geometry/buoy.obj")).unwrap();
    let faces: Vec<&str> = obj.lines().filter(|l| l.starts_with("f ")).collect();
    let open: String = obj.lines().filter(|l| !l.starts_with("f ")).chain(faces[..faces.len() - 2].iter().copied()).collect::<Vec<_>>().join("\n");
    std::fs::write(dir.join("open.obj"), open).unwrap();
    let base = "[simulation]\ndimension = 3\ndx = 0.05\nend_time = 0.1\ngravity = [0.0, 0.0, -9.81]\n[[fluid]]\nname = \"water\"\ndensity = 1000.0\n";
    for (extra, key) in [
        ("[[fill]]\nmesh = { file = \"open.obj\" }\n", "fill[0].mesh.file"),
        ("[[fill]]\nbox = { min = [-1.0, -1.0, -1.0], max = [1.0, 1.0, 0.0] }\n[[body]]\nmesh = { file = \"open.obj\", scale = 0.5 }\ndensity = 500.0\n", "body[0].mesh.file"),
        ("[[fill]]\nbox = { min = [-1.0, -1.0, -1.0], max = [1.0, 1.0, 0.0] }\n[[boundary]]\nmodel = \"adami2012\"\nmesh = { file = \"open.obj\" }\n", "boundary[0].mesh.file"),
    ] {
        let path = dir.join("scene.toml");
        std::fs::write(&path, format!("{base}{extra}")).unwrap();
        let err = match Simulation::from_toml_file(&path, &[]) {
            Err(e) => e,
            Ok(_) => panic!("{key}: the open mesh was accepted"),
        };
        println!("{err}");
        assert_eq!(err.key, key);
        assert!(err.line.is_some() && err.message.contains("hole") && err.message.contains("edge ("), "{err}");
    }
    // As force particles (the default for a mesh wall) an open mesh is a wall.
    let path = dir.join("scene.toml");
    std::fs::write(&path, format!("{base}[[fill]]\nbox = {{ min = [-0.4, -0.4, -0.4], max = [0.4, 0.4, 0.0] }}\n[[boundary]]\nmesh = {{ file = \"open.obj\" }}\n")).unwrap();
    Simulation::from_toml_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_dir_all(&dir);
}

