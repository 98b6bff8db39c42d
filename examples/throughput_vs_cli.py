"""Throughput of the Python path against the CLI on the same scene (particle-steps per second, as
both write it to run.json).

Runs, alternately and `--repeat` times each, `sph run SCENE --set simulation.end_time=T --quiet`
and `Simulation.from_toml(SCENE, {...}).run(out=..., progress=False)` in a fresh interpreter, and
prints the median of each, the ratio of the medians and the geometric mean of the ratios of
paired (back-to-back) runs. Run it on an otherwise idle machine. `--threads N` sets
RAYON_NUM_THREADS for both.

    python examples/throughput_vs_cli.py --sph target/release/sph
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

PY_RUN = """
import sys, sph_rs
sim = sph_rs.Simulation.from_toml(sys.argv[1], overrides={"simulation.end_time": float(sys.argv[2])})
sim.run(out=sys.argv[3], progress=False)
"""


def rate(out: Path) -> float:
    """particle_steps_per_second from a run's run.json."""
    return float(json.loads((out / "run.json").read_text())["particle_steps_per_second"])


def main() -> None:
    """Alternate CLI and Python runs; print both medians and their ratio."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=REPO / "cases" / "dam_break_2d.toml")
    ap.add_argument("--end-time", type=float, default=0.1)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=None, help="RAYON_NUM_THREADS for both (default: all cores)")
    ap.add_argument("--sph", default=os.environ.get("SPH_CLI") or shutil.which("sph") or str(REPO / "target" / "release" / "sph"))
    args = ap.parse_args()

    env = dict(os.environ)
    if args.threads:
        env["RAYON_NUM_THREADS"] = str(args.threads)
    cli, py = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            out = Path(tmp) / f"cli{i}"
            subprocess.run(
                [args.sph, "run", str(args.scene), "--set", f"simulation.end_time={args.end_time}", "--quiet", "--out", str(out)],
                check=True,
                env=env,
            )
            cli.append(rate(out))
            out = Path(tmp) / f"py{i}"
            subprocess.run([sys.executable, "-c", PY_RUN, str(args.scene), str(args.end_time), str(out)], check=True, env=env)
            py.append(rate(out))
            print(f"run {i}: CLI {cli[-1] / 1e6:.3f} M/s, Python {py[-1] / 1e6:.3f} M/s", flush=True)
    c, p = statistics.median(cli), statistics.median(py)
    paired = statistics.geometric_mean([b / a for a, b in zip(cli, py)])
    print(
        f"median: CLI {c / 1e6:.3f} M particle-steps/s, Python {p / 1e6:.3f} M particle-steps/s, "
        f"Python/CLI = {p / c:.3f} (medians), {paired:.3f} (geometric mean of paired runs)"
    )


if __name__ == "__main__":
    main()
