#!/usr/bin/env bash
# Peers side by side (issue 5 part 5; not in CI): a throwaway virtual environment with PySPH and
# SPlisHSPlasH's pysplishsplash from the package index, the same 2D dam break as
# bench/peer_dam_break_2d.toml (1 m x 2 m column, 4 m x 4 m tank) at the same spacing in each code,
# THREADS threads each (1), to t = END; prints throughput and front error against Martin & Moyce.
#   bash bench/peers/run.sh            (DX=0.03 → ~2,200 fluid particles; ~5-10 min on 2 cores)
# Our dfsph runs at each cfl:tolerance of OURS_DFSPH, SPlisHSPlasH's DFSPH at each maxError (%) of
# SPLISH_ERRORS (default 0.01, its own default, and 0.1); PYSPH=0 leaves PySPH out, SPLISH_METHODS=dfsph
# its WCSPH. The table gives each run's density iterations per step.
set -uo pipefail
cd "$(dirname "$0")/../.."
# THREADS=1 by default: on a shared 2-core machine OpenMP codes run slower with 2 threads than 1.
DX=${DX:-0.03} END=${END:-0.6} EVERY=${EVERY:-0.02} THREADS=${THREADS:-1}
work=${WORK:-$(mktemp -d)}
venv=$work/venv
echo "machine: $(nproc)-core $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) VM; load $(cut -d' ' -f1-3 /proc/loadavg); $(date -u +%FT%TZ)"
if [[ ! -x $venv/bin/python ]]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --upgrade pip setuptools wheel cython numpy h5py
  "$venv/bin/pip" install -q pysph || echo "PySPH: pip install failed"
  "$venv/bin/pip" install -q pysplishsplash || echo "pysplishsplash: pip install failed"
fi
py=$venv/bin/python
cargo build --release -p sph-cli >/dev/null 2>&1
dirs=()
mem() { /usr/bin/time -f %M -o "$1.rss" "${@:2}"; } # peak resident set [KiB] into RUN_DIR.rss
# ours: the weakly compressible scheme as the scene has it (boundary force particles), then the
# divergence-free scheme (dfsph needs pressure-carrying walls: adami2012 wall particles)
mem "$work/sph" ./target/release/sph run bench/peer_dam_break_2d.toml --out "$work/sph" --quiet --threads "$THREADS" \
  --set simulation.dx=$DX --set simulation.end_time=$END --set simulation.output_interval=$EVERY \
  && "$py" bench/peers/ours_fronts.py "$work/sph" $DX && dirs+=("$work/sph")
# dfsph at each CFL:TOLERANCE of OURS_DFSPH (cfl 0.4 is SPlisHSPlasH's cflFactor 1; tolerance the
# mean density error as a fraction: 1e-4 = its maxError 0.01%)
for ct in ${OURS_DFSPH:-0.2:1e-4 0.4:1e-4 0.4:1e-3}; do
  cfl=${ct%%:*}; tol=${ct#*:}; d="$work/sph_dfsph_cfl${cfl}_tol${tol}"
  mem "$d" ./target/release/sph run bench/peer_dam_break_2d.toml --out "$d" --quiet --threads "$THREADS" \
    --set simulation.dx=$DX --set simulation.end_time=$END --set simulation.output_interval=$EVERY \
    --set simulation.scheme=dfsph --set 'boundary[0].model=adami2012' \
    --set simulation.dfsph.cfl=$cfl --set simulation.dfsph.max_density_error=$tol \
    && "$py" bench/peers/ours_fronts.py "$d" $DX "DFSPH, Wendland C2, cfl $cfl, density tolerance $tol, adami2012 walls" && dirs+=("$d")
done
# PySPH (its first run compiles its kernels with Cython: excluded from its solver time); PYSPH=0 skips it
if [[ ${PYSPH:-1} == 0 ]]; then
  :
elif OMP_NUM_THREADS=$THREADS mem "$work/pysph" "$py" bench/peers/pysph_dam_break.py $DX $END $EVERY "$work/pysph" > "$work/pysph.log" 2>&1; then
  dirs+=("$work/pysph")
else
  echo "PySPH failed:"; tail -5 "$work/pysph.log"
fi
# SPlisHSPlasH: the wheel's bundled libGLdispatch crashes (SIGSEGV in __glDispatchInit, called from
# the system libGLX at import); preloading the system libGLdispatch avoids it.
gl=$(ls /lib/x86_64-linux-gnu/libGLdispatch.so.0 /usr/lib64/libGLdispatch.so.0 2>/dev/null | head -1)
# DFSPH at each mean density tolerance of SPLISH_ERRORS (percent; 0.01 is its default)
for m in ${SPLISH_METHODS:-dfsph wcsph}; do
  for e in $([[ $m == dfsph ]] && echo ${SPLISH_ERRORS:-0.01 0.1} || echo -); do
    d="$work/splish_$m"; [[ $e != - ]] && d="${d}_$e"
    if SPLISH_MAX_ERROR=${e/-/0.01} LD_PRELOAD=$gl OMP_NUM_THREADS=$THREADS mem "$d" "$py" bench/peers/splishsplash_dam_break.py $DX $END $EVERY "$d" $m > "$d.log" 2>&1; then
      dirs+=("$d")
    else
      echo "SPlisHSPlasH $m failed:"; tail -5 "$d.log"
    fi
  done
done
"$py" bench/peers/compare.py validation/reference/dam_break_front.csv $DX "${dirs[@]}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); work dir $work"
