#!/bin/bash
# The runs behind docs/collision.md's tables: collidebench on the bunny and
# ant scenarios, every figure three times (builds eleven), logs in WORK/runs.
# Scenario files are generated into WORK (about 10 MB each), never committed.
#   tests/bench/collide_runs.sh SHARED_DIR WORK_DIR BUILD_DIR
# then: python3 tests/bench/collide_report.py WORK_DIR/runs docs/pictures/collision_first.svg
set -u
S=${1:?shared dir}; W=${2:?work dir}; BD=${3:?build dir}
B=$BD/tests/bench/collidebench
C=$S/bench/collide
M=$C/bunny_loop1.obj
A=$S/data/meshes/psb_ant_81.obj
[ -f "$M" ] && [ -f "$A" ] || { echo "no shared data in $S"; exit 77; }
mkdir -p "$W/runs" && cd "$W" || exit 1
for d in sparse:0.25 normal:0.5 dense:1.0; do
  n=${d%%:*}; f=${d##*:}
  [ -f bunny_loop1_K14_$n.scn ] || python3 $C/gen_scenario.py $M bunny_loop1_K14_$n.scn --instances 14 --density $f --steps 5000 --seed 1
  [ -f ant_K16_$n.scn ] || python3 $C/gen_scenario.py $A ant_K16_$n.scn --instances 16 --density $f --steps 5000 --seed 1
  zcat $C/ref/pairs_bunny_loop1_K14_${n}_first_5000.txt.gz > ref_$n.txt
  head -300 ref_$n.txt > ref300_$n.txt
done
# first contact, 5000 steps; the pair logs against the reference. Three
# runs of everything, six more of OBB and 18-DOP (bunny and ant in turn):
# the machine is shared and single runs vary by 30%
for rep in 1 2 3; do for d in sparse normal dense; do for bv in obb kdop18 aabb; do for top in topdown components; do
  $B $M bunny_loop1_K14_$d.scn --bv $bv --top $top --mode first --pairs runs/pairs_first_${d}_${bv}_${top}.txt > runs/first_${d}_${bv}_${top}_$rep.log 2>&1
  [ $rep = 1 ] && { cmp -s runs/pairs_first_${d}_${bv}_${top}.txt ref_$d.txt && echo "$d $bv $top first: pair log identical" || echo "$d $bv $top first: pair log DIFFERS"; }
done; done; done; done
for rep in 4 5 6 7 8 9; do for d in sparse normal dense; do for bv in obb kdop18; do for top in topdown components; do
  $B $M bunny_loop1_K14_$d.scn --bv $bv --top $top --mode first > runs/first_${d}_${bv}_${top}_$rep.log 2>&1
  $B $A ant_K16_$d.scn --bv $bv --top $top --mode first > runs/ant_first_${d}_${bv}_${top}_$rep.log 2>&1
done; done; done; done
# all contacts, the first 300 steps (three more runs of OBB below)
for rep in 1 2 3; do for d in sparse normal dense; do for bv in obb kdop18; do for top in topdown components; do
  $B $M bunny_loop1_K14_$d.scn --bv $bv --top $top --mode all --steps 300 --pairs runs/pairs_all_${d}_${bv}_${top}.txt > runs/all_${d}_${bv}_${top}_$rep.log 2>&1
  [ $rep = 1 ] && { cmp -s runs/pairs_all_${d}_${bv}_${top}.txt ref300_$d.txt && echo "$d $bv $top all (300 steps): pair log identical" || echo "$d $bv $top all: pair log DIFFERS"; }
done; done; done; done
for rep in 4 5 6; do for d in sparse normal dense; do for top in topdown components; do
  $B $M bunny_loop1_K14_$d.scn --bv obb --top $top --mode all --steps 300 > runs/all_${d}_obb_${top}_$rep.log 2>&1
done; done; done
# all contacts over the 5000 steps, top-down OBB, once (about 8 minutes)
for d in sparse normal dense; do
  $B $M bunny_loop1_K14_$d.scn --bv obb --top topdown --mode all --pairs runs/pairs_full_all_$d.txt > runs/full_all_$d.log 2>&1
  cmp -s runs/pairs_full_all_$d.txt ref_$d.txt && echo "$d obb topdown all (5000 steps): pair log identical" || echo "$d all: pair log DIFFERS"
done
# builds
for bv in obb kdop18 aabb; do for top in topdown components; do
  $B $M bunny_loop1_K14_sparse.scn --bv $bv --top $top --mode first --steps 1 --build-reps 21 > runs/build_${bv}_${top}.log 2>&1
done; done
# the ant x 16
for rep in 1 2 3; do for d in sparse normal dense; do for bv in obb kdop18; do for top in topdown components; do
  $B $A ant_K16_$d.scn --bv $bv --top $top --mode first > runs/ant_first_${d}_${bv}_${top}_$rep.log 2>&1
done; done; done; done
for d in sparse normal dense; do for top in topdown components; do
  $B $A ant_K16_$d.scn --bv obb --top $top --mode all --steps 300 > runs/ant_all_${d}_obb_${top}_1.log 2>&1
done; done
for bv in obb kdop18; do for top in topdown components; do
  $B $A ant_K16_sparse.scn --bv $bv --top $top --mode first --steps 1 --build-reps 11 > runs/ant_build_${bv}_${top}.log 2>&1
done; done
