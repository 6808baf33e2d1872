#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The chute race beside LAMMPS (docs/performance.md, "Side by side with LAMMPS"): the same 32,000
# particles of LAMMPS's granular chute benchmark, in interleaved pairs pinned to one core:
#   LAMMPS gran/hertz/history           vs  burden lammps-hertz           (goal: burden >= 1.5x)
#   LAMMPS granular hertz/material +
#          mindlin + rolling sds        vs  burden hertz-mindlin-rolling  (goal: burden >= 3x)
# Prints each run's ns per particle-step, the per-pair ratio (LAMMPS time / burden time), the
# medians, and both codes' final translational and rotational kinetic energies (physics check).
# Without LAMMPS it says so and runs burden alone.
#
#   bench/race_lammps.sh [-n rounds] [-s steps] [-c core] [-d data.chute] [bench_chute]
#     rounds 3, steps 5000, core 1, data shared/anchors/lammps-chute/data.chute (found beside the
#     repository or in it), bench_chute build/native/bench/bench_chute
#   LMP=/path/to/lmp bench/race_lammps.sh      (else the lmp found on PATH)
# LAMMPS: Debian's source package (apt-get source lammps), serial, PKG_GRANULAR only, -O3
# -march=native; see docs/performance.md. Plain bash + awk.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)

rounds=3
steps=5000
core=1
data=""
while getopts "n:s:c:d:h" opt; do
  case $opt in
    n) rounds=$OPTARG ;;
    s) steps=$OPTARG ;;
    c) core=$OPTARG ;;
    d) data=$OPTARG ;;
    h) sed -n '3,17p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
bench=${1:-$repo/build/native/bench/bench_chute}

if [[ -z $data ]]; then
  for d in "$repo/shared/anchors/lammps-chute/data.chute" "$repo/../shared/anchors/lammps-chute/data.chute"; do
    if [[ -f $d ]]; then data=$d; break; fi
  done
fi
[[ -n $data && -f $data ]] || { echo "race_lammps: no data.chute (pass -d PATH)" >&2; exit 2; }
data=$(cd "$(dirname "$data")" && pwd)/$(basename "$data")
[[ -x $bench ]] || { echo "race_lammps: no burden bench_chute at $bench (cmake --preset native && cmake --build build/native --target bench_chute, or pass its path)" >&2; exit 2; }

lmp=${LMP:-$(command -v lmp || command -v lmp_serial || true)}
if [[ -n $lmp && ! -x $lmp ]]; then echo "race_lammps: LMP=$lmp is not executable" >&2; exit 2; fi

pin=()
if command -v taskset > /dev/null; then pin=(taskset -c "$core"); else echo "race_lammps: no taskset, runs are not pinned"; fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# burden: bench_chute DATA STEPS LAW -> "ns ke rot"
run_burden() {
  "${pin[@]}" "$bench" "$data" "$steps" "$1" > "$tmp/out" 2>&1 || { cat "$tmp/out" >&2; exit 1; }
  awk '/ns\/particle-step/ {
         for (i = 1; i <= NF; ++i) if ($i == "ns/particle-step") ns = $(i - 1)
         s = $0; sub(/.*, KE /, "", s); split(s, a, /[ ,)]/); ke = a[1]
         s = $0; sub(/.*rot KE /, "", s); sub(/\).*/, "", s); rot = s
         print ns, ke, rot }' "$tmp/out"
}

# LAMMPS: lmp -in INPUT -> "ns ke rot cpu%" from the loop time, the last thermo line and its CPU use
run_lammps() {
  (cd "$tmp" && "${pin[@]}" "$lmp" -in "$here/lammps/$1" -var data "$data" -var steps "$steps" -log none -echo none \
     > "$tmp/out" 2>&1) || { cat "$tmp/out" >&2; exit 1; }
  awk -v steps="$steps" '
    $1 == "Step" { thermo = 1; next }
    /^Loop time of/ { t = $4; n = $NF == "atoms" ? $(NF - 1) : 32000; thermo = 0 }
    /% CPU use/ { cpu = $1 }
    thermo && $1 == steps { ke = $3; rot = $4 }
    END { if (t == "") exit 1; printf "%.1f %s %s %s\n", t / (steps * n) * 1e9, ke, rot, cpu }' "$tmp/out" \
    || { echo "race_lammps: no loop time in LAMMPS's output:" >&2; cat "$tmp/out" >&2; exit 1; }
}

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else printf "%.4g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

echo "chute race: $steps steps, $rounds rounds, pinned to core $core"
echo "  data    $data"
echo "  burden  $bench"
if [[ -z $lmp ]]; then
  echo "  LAMMPS  not found (set LMP or put lmp on PATH): running burden only"
  printf "%-7s %-24s %10s %16s %12s\n" round law ns/p-step KE "rot KE"
  for ((r = 1; r <= rounds; ++r)); do
    for law in lammps-hertz hertz-mindlin-rolling; do
      read -r ns ke rot < <(run_burden $law)
      printf "%-7s %-24s %10s %16s %12s\n" "$r" "$law" "$ns" "$ke" "$rot"
    done
  done
  exit 0
fi
echo "  LAMMPS  $lmp ($("$lmp" -h 2>/dev/null | awk '/^Large-scale/ { sub(/^Large-scale[^-]*- /, ""); print; exit }'))"
echo "  ns/particle-step, single core; ratio = LAMMPS time / burden time; LAMMPS ns = loop time / (steps x atoms)"
echo "  LAMMPS CPU: the share of its wall time it got the core, as it reports it (under 100 %: the core was shared)"

pairs=("hertz|in.chute.hertz|lammps-hertz|1.5" "granular|in.chute.granular|hertz-mindlin-rolling|3")
declare -A L B R E
printf "\n%-6s %-10s %10s %10s %8s %12s\n" round pair LAMMPS burden ratio "LAMMPS CPU"
for ((r = 1; r <= rounds; ++r)); do
  for p in "${pairs[@]}"; do
    IFS='|' read -r name input law goal <<< "$p"
    # alternate which code goes first, so neither always runs on a warm or a cold machine
    if ((r % 2)); then
      read -r lns lke lrot lcpu < <(run_lammps "$input"); read -r bns bke brot < <(run_burden "$law")
    else
      read -r bns bke brot < <(run_burden "$law"); read -r lns lke lrot lcpu < <(run_lammps "$input")
    fi
    ratio=$(awk -v a="$lns" -v b="$bns" 'BEGIN { printf "%.2f", a / b }')
    printf "%-6s %-10s %10s %10s %8s %12s\n" "$r" "$name" "$lns" "$bns" "$ratio" "$lcpu"
    L[$name]+=" $lns"; B[$name]+=" $bns"; R[$name]+=" $ratio"
    E[$name]="$lke $lrot $bke $brot"
  done
done

printf "\nmedians of %d rounds\n%-10s %-52s %10s %10s %8s %6s\n" "$rounds" pair "LAMMPS vs burden" LAMMPS burden ratio goal
for p in "${pairs[@]}"; do
  IFS='|' read -r name input law goal <<< "$p"
  lm=$(median <<< "${L[$name]}"); bm=$(median <<< "${B[$name]}"); rmed=$(median <<< "${R[$name]}")
  case $name in
    hertz) what="gran/hertz/history vs lammps-hertz" ;;
    granular) what="granular h/mat+mindlin+sds vs hertz-mindlin-rolling" ;;
  esac
  met=$(awk -v r="$rmed" -v g="$goal" 'BEGIN { print (r >= g ? "met" : "not met") }')
  printf "%-10s %-52s %10s %10s %8s %6s %s\n" "$name" "$what" "$lm" "$bm" "$rmed" "${goal}x" "$met"
done

printf "\nphysics check: kinetic energies after %d steps (reduced units; last round)\n" "$steps"
printf "%-10s %16s %16s %9s %14s %14s %9s\n" pair "LAMMPS KE" "burden KE" diff "LAMMPS rot" "burden rot" diff
for p in "${pairs[@]}"; do
  IFS='|' read -r name input law goal <<< "$p"
  read -r lke lrot bke brot <<< "${E[$name]}"
  awk -v n="$name" -v lk="$lke" -v lr="$lrot" -v bk="$bke" -v br="$brot" 'BEGIN {
    printf "%-10s %16.8g %16.8g %8.3f%% %14.8g %14.8g %8.3f%%\n", n, lk, bk, 100 * (bk - lk) / lk, lr, br, 100 * (br - lr) / lr }'
done
