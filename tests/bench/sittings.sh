#!/bin/bash
# Repeated sittings of the contraction benchmarks (issue 4), so that a
# figure is a median over the machine's phases rather than one run's.
#   tests/bench/sittings.sh BUILD COUNT [GAP_SECONDS]
# BUILD: a configured Release build with the benchmarks (bench_meshopt needs
# meshoptimizer); COUNT sittings, GAP_SECONDS (default 180) apart. Each
# prints one line: the time; bench_load's fgets reference (how fast the
# machine is right now, in ms); bench_contract 5's median, first run and
# bytes/face on the dragon, the armadillo and the 10k animal; then
# bench_meshopt 8's medians and ratio (quartiles) on the armadillo, the 10k
# and 100k animals and the dragon. The dragon is /tmp/dragon.obj, made by
#   gzip -dc ../shared/data/meshes/dragon_vrip.obj.gz > /tmp/dragon.obj
# The binaries are copied first, so that rebuilding BUILD meanwhile does
# not change what runs. Never run by ctest.
set -eu
[ $# -ge 2 ] || { sed -n 2,15p "$0"; exit 2; }
top=$(cd "$(dirname "$0")/../.." && pwd)
arm="$top/../shared/data/meshes/armadillo.obj"
bin=$(mktemp -d); trap 'rm -rf "$bin"' EXIT
for b in load contract meshopt; do cp "$1/tests/bench/bench_$b" "$bin/"; done
for i in $(seq "$2"); do
  f=$("$bin/bench_load" /tmp/dragon.obj 3 2>&1 | grep "fgets + strtof  " | awk '{print $4}')
  r=$("$bin/bench_contract" 5 /tmp/dragon.obj "$arm" shape:animal:10000 2>&1 |
      grep -E "^dragon|^armad|^animal" | awk '{printf "%s %s %s %s | ", $1, $4, $5, $7}')
  m=$("$bin/bench_meshopt" 8 "$arm" shape:animal:10000 shape:animal:100000 /tmp/dragon.obj 2>&1 |
      grep -E "^dragon|^armad|^animal" |
      awk '{printf "%s %s mdc %s mopt %s ratio %s %s %s | ", $1, $2, $4, $5, $8, $9, $10}')
  echo "$(date +%H:%M:%S) fgets $f | $r $m"
  if [ "$i" -lt "$2" ]; then sleep "${3:-180}"; fi
done
