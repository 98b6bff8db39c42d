#!/usr/bin/env bash
# The strict check for "a term the scene does not name costs nothing": the baseline scene of
# bench/terms.sh (no optional term) run by this build and by a build whose optional-term branches
# in the pair loops are compiled out (crates/sph-core/src/forces.rs: `if diff.is_some() {` and
# `if visc.is_some() || art.is_some() {` replaced by `if false {`, in a throwaway copy of the
# tree). Callgrind instructions per step (1 thread; STEPS_HI - STEPS_LO steps) and the final
# positions (must be bit-identical: the compiled-out code is dead for this scene).
#   bash bench/terms_compiled_out.sh        (~5 min: builds sph-core and sph-cli once more)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS_LO=${STEPS_LO:-10} STEPS_HI=${STEPS_HI:-30} REPS=${REPS:-5} WALL_STEPS=${WALL_STEPS:-300}
cargo build --release -p sph-cli >/dev/null 2>&1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
co=$tmp/tree
mkdir -p $co
git ls-files -z | tar --null -T - -c | tar -x -C $co
f=$co/crates/sph-core/src/forces.rs
sed -i -E 's/^(\s*)if diff\.is_some\(\) \{$/\1if false {/; s/^(\s*)if visc\.is_some\(\) \|\| art\.is_some\(\) \{$/\1if false {/' $f
n=$(grep -c '^\s*if false {$' $f)
[[ $n == 2 ]] || { echo "patch did not apply ($n of 2 branches): forces.rs changed; update this script"; exit 1; }
mkdir -p $co/target && cp -r target/release $co/target/   # reuse the compiled dependencies (HDF5)
(cd $co && CARGO_TARGET_DIR=$co/target cargo build --release -p sph-cli >/dev/null 2>&1)
# the baseline scene of bench/terms.sh
source <(sed -n '/^base()/,/^}/p' bench/terms.sh)
base "" "" > $tmp/base.toml
ir() {
  valgrind --tool=callgrind --callgrind-out-file=$tmp/cg "$1" run $tmp/base.toml --out $tmp/o --quiet --threads 1 \
    --set simulation.max_steps=$2 >/dev/null 2>&1
  grep -m1 '^summary:' $tmp/cg | awk '{print $2}'
}
echo "machine: $(nproc)-core $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) VM; $(date -u +%FT%TZ)"
echo
echo "| build | instructions/step | vs this build |"
echo "|---|---|---|"
declare -A per
for b in this compiled_out; do
  bin=./target/release/sph; [[ $b == compiled_out ]] && bin=$co/target/release/sph
  lo=$(ir $bin $STEPS_LO); hi=$(ir $bin $STEPS_HI)
  per[$b]=$(( (hi - lo) / (STEPS_HI - STEPS_LO) ))
  "$bin" run $tmp/base.toml --out $tmp/pos_$b --quiet --threads 1 --set simulation.max_steps=$STEPS_HI --set simulation.output_interval=0.0002
  python3 -c "p, b = ${per[$b]}, ${per[this]}; print(f'| $b | {p/1e6:.3f} M | {100*(p/b-1):+.2f}% |')"
done
# Same physics: the diagnostics of the last frame (energies to 12 digits, momentum, max speed)
# must be identical.
if [[ "$(tail -1 $tmp/pos_this/diagnostics.csv)" == "$(tail -1 $tmp/pos_compiled_out/diagnostics.csv)" ]]; then
  echo; echo "last diagnostics row (step $STEPS_HI): identical"
else
  echo; echo "last diagnostics row: DIFFERENT"; tail -1 $tmp/pos_this/diagnostics.csv $tmp/pos_compiled_out/diagnostics.csv
fi

# CPU time per step, the two builds interleaved (REPS pairs; (t(2n) - t(n))/n, user+sys, 1 thread).
cpu() {
  /usr/bin/time -f "%U %S" -o $tmp/time "$1" run $tmp/base.toml --out $tmp/o_w --quiet --threads 1 --set simulation.max_steps=$2
  awk '{print $1 + $2}' $tmp/time
}
echo
echo "| pair | this: CPU ms/step | compiled out: CPU ms/step | ratio |"
echo "|---|---|---|---|"
for r in $(seq $REPS); do
  row=()
  for bin in ./target/release/sph $co/target/release/sph; do
    a=$(cpu $bin $WALL_STEPS); b=$(cpu $bin $((2 * WALL_STEPS)))
    row+=($(python3 -c "print(1000 * ($b - $a) / $WALL_STEPS)"))
  done
  python3 -c "a, b = ${row[0]}, ${row[1]}; print(f'| $r | {a:.2f} | {b:.2f} | {b/a:.3f} |')"
done
