#!/usr/bin/env bash
# Regenerates the committed speed-accuracy studies in validation/studies/<name>/ (study.md, study.csv,
# study.png) with `sph study` (dam_break_wall_pressure_cfl: `sph run` and probe_pressure_cfl.py, which
# needs numpy and matplotlib in validation/.venv). Each run uses one thread (--threads 1); studies run
# two at a time (STREAMS=1 for one). About 20-30 minutes on a 2-core machine. Not run by CI.
#   bash validation/studies/run.sh            # all studies
#   bash validation/studies/run.sh dam_break   # only the studies whose name starts with dam_break
#   bash validation/studies/run.sh dam_break_scheme,hydrostatic_scheme   # several prefixes
set -euo pipefail
cd "$(dirname "$0")/../.."
if [[ -z "${SPH:-}" ]]; then
  cargo build --release -p sph-cli
  SPH=target/release/sph
fi
ONLY="${1:-}"
STREAMS="${STREAMS:-2}"
OUT=validation/studies
KERNELS=wendland_c2,wendland_c4,cubic_spline,quintic_spline,gaussian

study() { # name scene args...
  local name=$1 scene=$2; shift 2
  if [[ -n "$ONLY" ]]; then # a comma-separated list of name prefixes
    local hit=0 pre
    for pre in ${ONLY//,/ }; do [[ "$name" == "$pre"* ]] && hit=1; done
    [[ $hit == 1 ]] || return 0
  fi
  nice -n 10 "$SPH" study "cases/$scene.toml" --threads 1 --out "$OUT/$name" --title "Study: $name" "$@" \
    > "$OUT/$name.log" 2>&1 || { echo "study $name failed (see $OUT/$name.log)"; return 1; }
  echo "done: $name"
}

# Poiseuille: a 1 mm channel, periodic length widened to 1 mm so that L/12, L/18, L/27 all fit (three
# kernel supports at h/dx = 2); dx with full precision so that the fill counts are exact.
POIS=(--set "simulation.domain.min=[0.0,-5.0e-4]" --set "simulation.domain.max=[1.0e-3,1.2e-3]"
      --set "fill[0].box.max=[1.0e-3,1.0e-3]" --set "boundary[0].box.max=[1.0e-3,1.0e-3]")
POIS_DX=8.333333333333333e-5,5.555555555555556e-5,3.7037037037037037e-5
# Dam break: a/20, a/20√2, a/40 (a = 0.146 m) against Martin & Moyce to T = 2.95 (t = 0.2545 s).
DB=(--reference validation/reference/dam_break_front_si.csv)
DB_DX=0.0073,0.005161879502661769,0.00365
# Hydrostatic: settle until t = 1 s, sample p(0) at 1.5 and 2 s.
# The hydrostatic studies were measured on cases/hydrostatic_2d.toml as it was before 2026-12-22
# (h = 1.3 dx, the first second damped); these overrides keep that scene.
HY=(--set simulation.end_time=2.0 --set simulation.h_over_dx=1.3 --set 'simulation.damping={ until = 1.0 }')
HY_DX=0.04,0.028571428571428571,0.02
# Taylor-Green: decay rate over t in [0, 1].
TG_DX=0.04,0.02,0.01
# The CFL factors of the *_cfl studies (simulation.cfl must lie in (0, 1]).
CFL=0.1,0.2,0.3,0.4,0.6,0.8,1.0

# Run two groups of studies: one after the other with STREAMS=1, else side by side.
streams() {
  if [[ "$STREAMS" == 1 ]]; then
    "$1"; "$2"
  else
    "$1" & local a=$!
    "$2" & local b=$!
    wait $a; wait $b
  fi
}

stream_a() {
  study dam_break_resolution dam_break_2d "${DB[@]}" --vary simulation.dx=$DB_DX
  study dam_break_kernel dam_break_2d "${DB[@]}" --set simulation.dx=0.005161879502661769 --vary simulation.kernel=$KERNELS
  study dam_break_cfl dam_break_2d "${DB[@]}" --set simulation.dx=0.005161879502661769 --vary simulation.cfl=$CFL
  study dam_break_diffusion dam_break_2d "${DB[@]}" --set simulation.dx=0.005161879502661769 \
    --vary 'simulation.density_diffusion=none,{ model = "fourtakas2019" }'
  study poiseuille_resolution_kernel poiseuille_2d "${POIS[@]}" --vary simulation.dx=$POIS_DX --vary simulation.kernel=$KERNELS
  # The viscous limit governs dt here (c0 = 10 v0), so cfl should change nothing: this checks it.
  study poiseuille_cfl poiseuille_2d "${POIS[@]}" --set simulation.dx=5.555555555555556e-5 --vary simulation.cfl=$CFL
}
stream_b() {
  study taylor_green_resolution taylor_green_2d --vary simulation.dx=$TG_DX
  study taylor_green_kernel taylor_green_2d --vary simulation.kernel=$KERNELS
  study taylor_green_cfl taylor_green_2d --vary simulation.cfl=$CFL
  study taylor_green_diffusion taylor_green_2d --vary 'simulation.density_diffusion=none,{ model = "fourtakas2019" }'
  study hydrostatic_resolution hydrostatic_2d "${HY[@]}" --vary simulation.dx=$HY_DX
  study hydrostatic_kernel hydrostatic_2d "${HY[@]}" --set simulation.dx=0.04 --vary simulation.kernel=$KERNELS
  study hydrostatic_cfl hydrostatic_2d "${HY[@]}" --set simulation.dx=0.04 --vary simulation.cfl=$CFL
  study hydrostatic_diffusion hydrostatic_2d "${HY[@]}" --set simulation.dx=0.04 \
    --vary 'simulation.density_diffusion=none,{ model = "fourtakas2019" }'
}
streams stream_a stream_b

# Dam break self-convergence of the kinetic energy (the front against experiment does not converge:
# its error is the model's, see dam_break_resolution).
study dam_break_self_kinetic dam_break_2d --set simulation.end_time=0.2545 --metric self --quantity kinetic_energy \
  --vary simulation.dx=$DB_DX

# Poiseuille's error floor: the sound speed (c0 = 10 v0 in the case) at L/27 and L/40.
study poiseuille_sound_speed poiseuille_2d "${POIS[@]}" --vary simulation.dx=3.7037037037037037e-5,2.5e-5 \
  --vary fluid[0].sound_speed=2.5e-4,1.0e-3

# Dam break at ratio-2 refinement a/20, a/40, a/80 against Martin & Moyce: the observed order column
# is that of the front series itself (self-convergence), the error that against experiment.
study dam_break_resolution_a80 dam_break_2d "${DB[@]}" --vary simulation.dx=0.0073,0.00365,0.001825

# The quality presets on each case: the case's own dx, cfl and kernel are removed so the preset's apply.
PRESET=(--vary simulation.dx=none --vary simulation.cfl=none --vary simulation.kernel=none --vary simulation.quality=draft,standard,fine)
presets_a() {
  study presets_dam_break dam_break_2d "${DB[@]}" "${PRESET[@]}"
}
presets_b() {
  study presets_poiseuille poiseuille_2d "${POIS[@]}" "${PRESET[@]}"
  study presets_taylor_green taylor_green_2d "${PRESET[@]}"
  study presets_hydrostatic hydrostatic_2d "${HY[@]}" "${PRESET[@]}"
}
streams presets_a presets_b

# The two schemes side by side (issue 15): weakly compressible (the cases' default) against
# divergence-free SPH (`simulation.scheme = "dfsph"`) at the same dx levels, and dfsph's own step and
# tolerance settings. Both cases use pressure-carrying walls (adami2012, dynamic_particles), which
# dfsph needs; density diffusion is ignored by dfsph (a warning).
# wcsph runs at CFL 0.2 here, as when these were measured (the cases now set their own, larger factor;
# dfsph ignores simulation.cfl and takes simulation.dfsph.cfl, default 0.2).
schemes_a() {
  study dam_break_scheme dam_break_2d "${DB[@]}" --set simulation.cfl=0.2 --vary simulation.scheme=wcsph,dfsph --vary simulation.dx=$DB_DX,0.0025809397513308846
  study dam_break_dfsph_cfl dam_break_2d "${DB[@]}" --set simulation.scheme=dfsph --set simulation.dx=0.005161879502661769 \
    --vary simulation.dfsph.cfl=0.1,0.2,0.4,0.8
  study dam_break_dfsph_tolerance dam_break_2d "${DB[@]}" --set simulation.scheme=dfsph --set simulation.dx=0.005161879502661769 \
    --vary simulation.dfsph.max_density_error=1e-2,1e-3,1e-4,1e-5
}
schemes_b() {
  study hydrostatic_scheme hydrostatic_2d "${HY[@]}" --set simulation.cfl=0.2 --vary simulation.scheme=wcsph,dfsph --vary simulation.dx=$HY_DX
  study hydrostatic_dfsph_cfl hydrostatic_2d "${HY[@]}" --set simulation.scheme=dfsph --set simulation.dx=0.04 \
    --vary simulation.dfsph.cfl=0.1,0.2,0.4,0.8
  study dam_break_wall_pressure dam_break_2d --set simulation.end_time=0.6 --set simulation.cfl=0.2 --metric self --quantity probe_pressure \
    --vary simulation.scheme=wcsph,dfsph --vary simulation.dx=0.0073,0.005161879502661769,0.00365
}
if [[ "${SCHEMES:-1}" == 1 ]]; then
  streams schemes_a schemes_b
fi

# The far-wall probe pressure of the dam break (a/28, to t = 0.6 s) against cfl. `sph study --metric
# self` compares runs that differ only in dx (with cfl varied alone every error is 0), so this runs
# `sph run` once per cfl and probe_pressure_cfl.py compares each probe series with that of the
# smallest cfl. The values 2-4% off 0.1, 0.2, 0.6, 0.8 and 1.0 show how far the series moves under a
# tiny change of dt (the impact is chaotic): that is the noise the other differences are read against.
WP_CFL=0.1,0.102,0.104,0.2,0.204,0.3,0.4,0.6,0.612,0.8,0.816,0.98,1.0
wall_pressure_cfl() {
  local name=dam_break_wall_pressure_cfl hit=1 pre
  if [[ -n "$ONLY" ]]; then
    hit=0
    for pre in ${ONLY//,/ }; do [[ "$name" == "$pre"* ]] && hit=1; done
  fi
  [[ $hit == 1 ]] || return 0
  [[ -x validation/.venv/bin/python ]] || { python3 -m venv validation/.venv; validation/.venv/bin/pip install -q numpy matplotlib; }
  local tmp c runs=()
  tmp=$(mktemp -d)
  : > "$OUT/$name.log"
  for c in ${WP_CFL//,/ }; do
    /usr/bin/time -f %U+%S -o "$tmp/cpu_$c.txt" nice -n 10 "$SPH" run cases/dam_break_2d.toml --threads 1 --quiet --out "$tmp/cfl_$c" \
      --set simulation.end_time=0.6 --set simulation.dx=0.005161879502661769 --set simulation.cfl=$c >> "$OUT/$name.log" 2>&1 \
      || { echo "study $name failed (see $OUT/$name.log)"; return 1; }
    mv "$tmp/cpu_$c.txt" "$tmp/cfl_$c/cpu.txt"
    runs+=("$c=$tmp/cfl_$c")
  done
  validation/.venv/bin/python validation/studies/probe_pressure_cfl.py "$OUT/$name" "Study: $name" "${runs[@]}"
  rm -rf "$tmp"
  echo "done: $name"
}
wall_pressure_cfl
