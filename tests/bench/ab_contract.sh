#!/bin/bash
# Compares two versions of src/contract.c in one process (see ab_contract.c).
#   tests/bench/ab_contract.sh BUILD A B MESH PAIRS
# BUILD: a configured Release build of this tree (its static library links
# the rest); A, B: git revisions, or paths to a contract.c; MESH: a mesh
# file, raw:PATH (cleanup off) or shape:NAME:FACES, as in the other
# benchmarks. Example:
#   tests/bench/ab_contract.sh build HEAD~1 HEAD /tmp/dragon.obj 8
set -eu
[ $# -ge 5 ] || { sed -n 2,9p "$0"; exit 2; }
build=$(cd "$1" && pwd); top=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --build "$build" --target meshdecomp_static >/dev/null
lib=$(find "$build" -name 'libmeshdecomp.a' | head -n 1)
flags="-O3 -DNDEBUG -std=c11 -I$top/include -I$top/src"
for x in A B; do
  v=$2; [ $x = B ] && v=$3
  if [ -f "$v" ]; then cp "$v" "$work/contract_$x.c"; else git -C "$top" show "$v:src/contract.c" > "$work/contract_$x.c"; fi
  cc $flags -Dmdc__contract=mdc__contract_$x -Dmdc__skel_free=mdc__skel_free_$x -c "$work/contract_$x.c" -o "$work/c_$x.o"
done
cc $flags "$top/tests/bench/ab_contract.c" "$work/c_A.o" "$work/c_B.o" "$lib" -lm -o "$work/ab_contract"
shift 3
"$work/ab_contract" "$@"
