#!/usr/bin/env bash
# Full-resolution validation: runs the cases above CI resolution and writes validation/RESULTS.md and
# PNG plots. Needs a Python with numpy, h5py and matplotlib: creates validation/.venv if absent.
# Then validation/schemes.py runs the cases with both schemes (validation/schemes.md and a section of
# RESULTS.md). Takes ~10-15 minutes on 2 cores (schemes.py ~10 more). Not run by CI (CI runs the same comparisons at modest resolution).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p sph-cli
if [[ ! -x validation/.venv/bin/python ]]; then
  python3 -m venv validation/.venv
  validation/.venv/bin/pip install -q numpy h5py matplotlib
fi
validation/.venv/bin/python validation/validate.py "$@"
validation/.venv/bin/python validation/schemes.py "$@"
