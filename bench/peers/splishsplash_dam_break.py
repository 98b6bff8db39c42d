"""SPlisHSPlasH (pysplishsplash wheel) 2D dam break with the geometry of
bench/peer_dam_break_2d.toml: a 1 m x 2 m column in a 4 m x 4 m box (volume-map walls, as its own
DamBreakModel_2D scene), particle spacing DX (particle radius DX/2; its cubic kernel has support
4 r = 2 DX), WCSPH with B = c0^2 rho0 / 7 for c0 = 62.64 m/s and a fixed dt = 0.2 DX / c0.

    python splishsplash_dam_break.py DX END_TIME FRAME_INTERVAL OUT_DIR [wcsph|dfsph]

Writes OUT_DIR/fronts.json like pysph_dam_break.py."""
import json
import os
import sys
import time

import pysplishsplash as sph

dx, end, every, out = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
method = sys.argv[5] if len(sys.argv) > 5 else "wcsph"
# DFSPH density tolerance in percent (SPlisHSPlasH's default 0.01; the runs before 2026-12-22 used 0.1)
max_error = float(os.environ.get("SPLISH_MAX_ERROR", "0.01"))
os.makedirs(out, exist_ok=True)
c0, rho0 = 62.64, 1000.0
models = os.path.join(os.path.dirname(sys.executable), "data", "models")
config = {
    "pause": False, "sim2D": True, "particleRadius": dx / 2, "gravitation": [0, -9.81, 0],
    "boundaryHandlingMethod": 2, "enablePartioExport": False, "enableVTKExport": False,
}
if method == "wcsph":
    config.update({"simulationMethod": 0, "cflMethod": 0, "timeStepSize": 0.2 * dx / c0,
                   "WCSPH": {"stiffness": c0 * c0 * rho0 / 7.0, "exponent": 7}})
else:
    config.update({"simulationMethod": 4, "cflMethod": 1, "cflFactor": 1, "cflMaxTimeStepSize": 0.005,
                   "DFSPH": {"minIterations": 2, "maxIterations": 100, "maxError": max_error, "maxIterationsV": 100,
                             "maxErrorV": 0.1, "enableDivergenceSolver": True}})
scene = {
    "Configuration": config,
    "Materials": [{"id": "Fluid", "density0": rho0, "viscosityMethod": 1, "Standard viscosity": {"viscosity": 0.01}}],
    "RigidBodies": [{"geometryFile": os.path.join(models, "UnitBox.obj"), "translation": [0, 2.0, 0],
                     "rotationAxis": [1, 0, 0], "rotationAngle": 0, "scale": [4, 4, 1], "isDynamic": False,
                     "isWall": True, "mapInvert": True, "mapThickness": 0.0, "mapResolution": [30, 30, 20]}],
    # x from -2 (the wall) to -1, y from 0 to 2, offset by one radius like its own 2D scene
    "FluidBlocks": [{"denseMode": 0, "start": [-2.0, 0.0, -1], "end": [-1.0, 2.0, 1],
                     "translation": [dx / 2, dx / 2, 0.0], "scale": [1, 1, 1]}],
}
path = os.path.join(out, "scene.json")
json.dump(scene, open(path, "w"), indent=1)

base = sph.Exec.SimulatorBase()
base.init(sceneFile=path, useGui=False, outputDir=out, stopAt=end, initialPause=False, useCache=False)
state = {"steps": 0, "next": every, "sampling": 0.0, "ts": [], "zs": []}


def on_step():
    # called after every time step; samples the front at the frame times
    state["steps"] += 1
    if state["steps"] == 1:
        state["t1"] = time.perf_counter()  # after the first step: set-up excluded
    tm = sph.TimeManager.getCurrent()
    if state["steps"] == 1 or tm.getTime() >= state["next"] - 1e-9:
        s = time.perf_counter()
        fluid = sph.Simulation.getCurrent().getFluidModel(0)
        n = fluid.numActiveParticles()
        state["n"] = n
        z = max(fluid.getPosition(i)[0] for i in range(n) if fluid.getPosition(i)[1] < 2 * dx)
        state["ts"].append(float(tm.getTime()))
        state["zs"].append(float(z) + 2.0)  # the wall is at x = -2
        if state["steps"] > 1:
            state["next"] += every
        state["sampling"] += time.perf_counter() - s


base.setTimeStepCB(on_step)
start = time.perf_counter()
base.run()
# solver_seconds: from the end of the first step (set-up, volume maps included, excluded) to the
# end, less the time spent sampling; steps counted over the same span.
wall = time.perf_counter() - state["t1"] - state["sampling"]
state["steps"] -= 1
label = f"DFSPH, maxError {max_error:g}%" if method != "wcsph" else "WCSPH"
json.dump({"code": f"SPlisHSPlasH 2.19.0 (pysplishsplash) {label}", "particles": state["n"], "fluid": state["n"],
           "steps": state["steps"], "solver_seconds": wall, "times": state["ts"], "fronts": state["zs"]},
          open(os.path.join(out, "fronts.json"), "w"))
