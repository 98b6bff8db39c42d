#!/usr/bin/env bash
# Instructions per step (valgrind/callgrind, 1 thread) of one or more `sph` binaries on the bench
# scenes: the bench/terms.sh baseline (dam break at a/40, no optional term) and
# cases/dam_break_2d.toml (viscosity, artificial viscosity, density diffusion). Ir of a 30-step run
# minus a 10-step run, over 20, so parsing, set-up and the first frame cancel. Deterministic, so
# it settles differences the noisy wall clock cannot.
#   bash bench/instructions.sh [SPH_BINARY ...]     (default: target/release/sph)
set -euo pipefail
cd "$(dirname "$0")/.."
bins=("$@"); [[ ${#bins[@]} -gt 0 ]] || bins=(target/release/sph)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat > $tmp/baseline.toml <<'TOML'
[simulation]
dimension = 2
dx = 0.00365
end_time = 10.0
output_interval = 1000.0
gravity = [0.0, -9.81]
[[fluid]]
name = "water"
density = 1000.0
reference_speed = 4.0
[[fill]]
box = { min = [0.0, 0.0], max = [0.146, 0.292] }
[[boundary]]
model = "force_particles"   # the walls every committed measurement used (the default is now adami2012)
box = { min = [0.0, 0.0], max = [0.584, 1.2] }
open = ["top"]
TOML
ir() { # binary scene steps (both scenes with the boundary force particle walls of every earlier measurement)
  local f=$tmp/cg.$RANDOM
  valgrind --tool=callgrind --callgrind-out-file=$f "$1" run "$2" --out $tmp/o --quiet --threads 1 \
    --set simulation.max_steps=$3 --set simulation.output_interval=1000 --set 'boundary[0].model="force_particles"' >/dev/null 2>&1
  grep -m1 '^summary:' $f | awk '{print $2}'; rm -f $f
}
echo "| binary | scene | instructions/step |"
echo "|---|---|---|"
for b in "${bins[@]}"; do
  for s in $tmp/baseline.toml cases/dam_break_2d.toml; do
    lo=$(ir $b $s 10); hi=$(ir $b $s 30)
    echo "| $b | $(basename $s) | $(python3 -c "print(f'{($hi - $lo) / 20 / 1e6:.3f} M')") |"
  done
done
