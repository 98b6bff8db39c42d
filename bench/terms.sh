#!/usr/bin/env bash
# Cost of each optional physics term (issue 5 part 4): the 2D dam break (cases/dam_break_2d.toml
# geometry, dx = a/40, 4,659 particles) with every optional term off (baseline), then each term on
# alone, then each term *named with zero strength*. Two measures:
#   - instructions per step (valgrind --tool=callgrind, 1 thread, deterministic): the Ir of a
#     STEPS_HI-step run minus that of a STEPS_LO-step run, over the difference, so scene parsing,
#     set-up and the first/last frame cancel;
#   - CPU seconds per step (1 thread; user+sys of a 2·WALL_STEPS-step run minus a WALL_STEPS-step
#     run, over WALL_STEPS; best of REPS): CPU time of one busy thread is far less disturbed by
#     other jobs on a shared machine than wall time. CALLGRIND=0 skips the instruction counts.
# Then the per-source-line Ir of the baseline on the lines that test for the optional terms,
# which is what a term the scene does not name costs (forces.rs). Prints Markdown tables.
#   bash bench/terms.sh            (~10 min on 2 cores; valgrind needed)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS_LO=${STEPS_LO:-10} STEPS_HI=${STEPS_HI:-30} WALL_STEPS=${WALL_STEPS:-300} REPS=${REPS:-3} CALLGRIND=${CALLGRIND:-1}
cargo build --release -p sph-cli >/dev/null 2>&1
SPH=$PWD/target/release/sph
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The base scene: [simulation] last, so the terms below can be appended to it.
base() {
  cat <<'TOML'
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
  echo "$1"   # extra tables (probes)
  cat <<'TOML'
[simulation]
dimension = 2
dx = 0.00365
end_time = 10.0
gravity = [0.0, -9.81]
TOML
  [[ "$2" == *output_interval* ]] || echo "output_interval = 1000.0"
  echo "$2"   # extra [simulation] keys
}

# name | extra tables | extra [simulation] keys | fluid viscosity
configs=(
  "baseline|||0"
  "viscosity (ν = 1e-6)||| 1.0e-6"
  "artificial viscosity (α = 0.02)||artificial_viscosity = 0.02|0"
  "density diffusion (Molteni, δ = 0.1)||density_diffusion = { model = \"molteni2009\", delta = 0.1 }|0"
  "density diffusion (Fourtakas, δ = 0.1)||density_diffusion = { model = \"fourtakas2019\", delta = 0.1 }|0"
  "shifting (A = 2)||shifting = { coefficient = 2.0 }|0"
  "probes (4, sampled every frame)|[[probe]]
position = [0.05, 0.05]
[[probe]]
position = [0.1, 0.1]
[[probe]]
position = [0.3, 0.01]
[[probe]]
position = [0.58, 0.02]|output_interval = 0.0005|0"
  "output (a frame every 0.0005 s ≈ 21 steps)||output_interval = 0.0005|0"
  "zero: viscosity = 0 named|||0.0"
  "zero: artificial_viscosity = 0||artificial_viscosity = 0.0|0"
  "zero: density_diffusion δ = 0||density_diffusion = { model = \"fourtakas2019\", delta = 0.0 }|0"
  "zero: shifting A = 0||shifting = { coefficient = 0.0 }|0"
)

scene() { # index
  local entry="${configs[$1]}"
  name=${entry%%|*}; rest=${entry#*|}; tables=${rest%%|*}; rest=${rest#*|}; keys=${rest%%|*}; nu=${rest#*|}
  if [[ "$nu" != "0" ]]; then
    base "$tables" "$keys" | sed "s/^reference_speed = 4.0/reference_speed = 4.0\nviscosity = ${nu// /}/"
  else
    base "$tables" "$keys"
  fi
}

ir() { # scene steps → total Ir
  local f=$tmp/cg.$RANDOM
  valgrind --tool=callgrind --callgrind-out-file=$f "$SPH" run "$1" --out $tmp/o_cg --quiet --threads 1 \
    --set simulation.max_steps=$2 >/dev/null 2>&1
  grep -m1 '^summary:' $f | awk '{print $2}'
  [[ -n "${3:-}" ]] && cp $f "$3"
  rm -f $f
}

echo "machine: $(nproc)-core $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) VM, $(free -g | awk '/Mem/{print $2}') GiB; $(date -u +%FT%TZ)"
echo
cpu() { # scene steps → user+sys CPU seconds of the whole process
  /usr/bin/time -f "%U %S" -o $tmp/time "$SPH" run "$1" --out $tmp/o_w --quiet --threads 1 --set simulation.max_steps=$2
  awk '{print $1 + $2}' $tmp/time
}
echo "| configuration | terms (sph check) | instructions/step | vs baseline | CPU ms/step (1T, best of $REPS) | vs baseline |"
echo "|---|---|---|---|---|---|"
base_ir=""; base_ms=""
for i in "${!configs[@]}"; do
  f=$tmp/s$i.toml
  scene $i > $f
  name=${configs[$i]%%|*}
  terms=$("$SPH" check $f | sed -n '/^physics:/,$p' | tail -n +2 | sed 's/^ *//' | cut -d: -f1 | grep -v -E '^(kernel|continuity|pressure|boundary_force|gravity)$' | paste -sd, - || true)
  [[ -z "$terms" ]] && terms="—"
  per=0
  if [[ $CALLGRIND == 1 ]]; then
    keep=""; [[ $i == 0 ]] && keep=$tmp/baseline.cg
    lo=$(ir $f $STEPS_LO); hi=$(ir $f $STEPS_HI $keep)
    per=$(( (hi - lo) / (STEPS_HI - STEPS_LO) ))
  fi
  best=""
  for r in $(seq $REPS); do
    a=$(cpu $f $WALL_STEPS); b=$(cpu $f $((2 * WALL_STEPS)))
    ms=$(python3 -c "print(1000 * ($b - $a) / $WALL_STEPS)")
    best=$(python3 -c "print(min(x for x in [$ms, ${best:-1e9}]))")
  done
  [[ -z "$base_ir" ]] && { base_ir=$per; base_ms=$best; }
  python3 -c "
per, b, ms, bm = $per, max($base_ir, 1), $best, $base_ms
ir = f'{per/1e6:.3f} M | {100*(per/b-1):+.2f}%' if per else '— | —'
print(f'| $name | $terms | {ir} | {ms:.2f} | {100*(ms/bm-1):+.1f}% |')"
done
[[ $CALLGRIND == 1 ]] || exit 0
echo
echo "Baseline: callgrind Ir ($STEPS_HI steps, whole program) on the source lines that test for the optional terms:"
echo
callgrind_annotate --auto=yes --show-percs=no --context=0 $tmp/baseline.cg 2>/dev/null \
  | grep -E 'is_some\(\)|diff\.map|hydro\.map|let (visc|art|diff|hydro) =|if let Some\((vs|av|g|sh)\)|\.damping' | sed 's/^/    /' || true
total=$(grep -m1 '^summary:' $tmp/baseline.cg | awk '{print $2}')
echo "    total Ir: $total"
