"""Front of our run (OUT_DIR from `sph run`): writes OUT_DIR/fronts.json like the peers' drivers.

    python ours_fronts.py OUT_DIR DX [LABEL]"""
import json
import os
import sys

import h5py

out, dx = sys.argv[1], float(sys.argv[2])
run = json.load(open(os.path.join(out, "run.json")))
ts, zs = [], []
with h5py.File(os.path.join(out, "particles.h5"), "r") as f:
    for name in sorted(f["frames"]):
        g = f["frames"][name]
        x, kind = g["position"][:], g["kind"][:]
        fl = x[kind == 0]
        ts.append(float(g.attrs["time"]))
        zs.append(float(fl[fl[:, 1] < 2 * dx, 0].max()))  # the wall is at x = 0, the floor at y = 0
label = sys.argv[3] if len(sys.argv) > 3 else "Wendland C2, DKD, MK walls, δ-SPH"
json.dump({"code": f"sph {run['version']} (this; {label})", "peak_rss_bytes": run.get("peak_rss_bytes", 0), "particles": run["n_fluid"] + run["n_boundary"] + run["n_wall"],
           "fluid": run["n_fluid"], "steps": run["steps"], "solver_seconds": run["wall_seconds"], "times": ts, "fronts": zs},
          open(os.path.join(out, "fronts.json"), "w"))
