#!/usr/bin/env bash
# Time to solution of the dfsph scheme on the peers' dam break (bench/peer_dam_break_2d.toml at
# dx = 0.03 m, the spacing of SPlisHSPlasH's run in "Peers side by side", to t = 0.6 s, 1 thread),
# with adami2012 walls (dfsph refuses force_particles), at cfl 0.2 (default) and 0.4, and our wcsph
# baseline as run.sh runs it. Prints steps, wall seconds, solver iterations, front error vs M&M.
set -e
cd "$(dirname "$0")/.."
cargo build --release -p sph-cli >/dev/null 2>&1
work=${WORK:-$(mktemp -d)}
S="--set simulation.dx=0.03 --set simulation.end_time=0.6 --set simulation.output_interval=0.02"
D="--set simulation.scheme=dfsph --set boundary[0].model=adami2012"
for run in "dfsph_cfl0.2:$D" "dfsph_cfl0.4:$D --set simulation.dfsph.cfl=0.4" "wcsph:"; do
  name=${run%%:*}; extra=${run#*:}
  ./target/release/sph run bench/peer_dam_break_2d.toml --out "$work/$name" --quiet --threads 1 $S $extra 2> "$work/$name.log"
  ./target/release/sph export --all --format csv "$work/$name" > /dev/null
  python3 bench/peers/fronts_csv.py "$work/$name" 0.03
done
