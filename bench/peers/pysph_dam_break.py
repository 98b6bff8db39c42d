"""PySPH's own 2D dam break (pysph.examples.dam_break_2d: WCSPH, PEC integrator, Wendland quintic,
h/dx 1.3, c0 = 10 sqrt(2 g 2 m), the 1 m x 2 m column in the 4 m x 4 m tank of
bench/peer_dam_break_2d.toml) at a given dx, with frames at fixed times.

    python pysph_dam_break.py DX END_TIME FRAME_INTERVAL OUT_DIR

Writes OUT_DIR/fronts.json: {"code", "particles", "fluid", "steps", "solver_seconds", "times", "fronts"}."""
import json
import os
import shutil
import sys

import pysph.solver.output
from pysph.examples.dam_break_2d import DamBreak2D
from pysph.solver.utils import get_files, load

# Write .npz frames even where h5py is importable: with h5py 3.x in this environment PySPH's HDF5
# output segfaulted mid-run (after 390 steps, in its solver loop); the .npz path ran through.
pysph.solver.output.has_h5py = lambda: False

dx, end, every, out = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
shutil.rmtree(out, ignore_errors=True)  # no frames of an earlier run
times = [round(every * k, 10) for k in range(1, int(round(end / every)) + 1)]


class Run(DamBreak2D):
    def configure_scheme(self):
        # The example's own solver settings (Wendland quintic, PEC, adaptive dt, n_damp = 50), plus
        # frames at our times only. (A second configure_solver() call would rebuild the solver
        # with defaults - cubic spline, fixed dt - which went unstable and segfaulted at t = 0.13.)
        orig = self.scheme.configure_solver

        def with_frames(**kw):
            kw.update(tf=end, output_at_times=times, pfreq=10**9)
            return orig(**kw)

        self.scheme.configure_solver = with_frames
        super().configure_scheme()


app = Run(fname="db")
app.run(([] if os.environ.get("PYSPH_OPENMP") == "0" else ["--openmp"]) + ["--dx", str(dx), "-d", out, "--tf", str(end)])
files = get_files(out, "db")
ts, zs = [], []
for f in files:
    d = load(f)
    fl = d["arrays"]["fluid"]
    x, y = fl.get("x"), fl.get("y")
    # the tank's inner wall is at x = 0 and the floor at y = 0 (get_2d_tank base_center [2, 0])
    near = y < 2.0 * dx
    ts.append(float(d["solver_data"]["t"]))
    zs.append(float(x[near].max()))
    n_fluid = len(x)
    n_all = sum(len(a.get("x")) for a in d["arrays"].values())
info = json.load(open(os.path.join(out, "db.info")))
steps = int(files[-1].rsplit("_", 1)[1].split(".")[0])
json.dump(
    {"code": "PySPH 1.0b2 WCSPH (PEC, Wendland quintic, its own dam_break_2d)", "particles": n_all, "fluid": n_fluid,
     "steps": steps, "solver_seconds": info["cpu_time"], "times": ts, "fronts": zs},
    open(os.path.join(out, "fronts.json"), "w"),
)
