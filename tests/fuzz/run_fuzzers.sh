#!/usr/bin/env bash
# Fuzzes every libFuzzer target of a build made with MDC_BUILD_FUZZERS=ON
# (docs/robustness.md), JOBS targets at a time, each for SECONDS, starting
# from its committed seed corpus, past findings and dictionary. New inputs go to a work
# directory, never into the source tree. Prints each target's final
# libFuzzer statistics (executions, cov, ft) and exits 1 when any target
# found something (crash, sanitizer report, leak, timeout, out of memory);
# the reproducer is then in WORK/<target>/, named crash-..., leak-..., ...
#
#   tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS [JOBS [TARGET...]]]
#
# Environment: MDC_FUZZ_WORK (default: a new directory under /tmp),
# MDC_FUZZ_FLAGS (more libFuzzer flags).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:?usage: run_fuzzers.sh BUILD_DIR [SECONDS [JOBS [TARGET...]]]}"
secs="${2:-60}"
jobs="${3:-2}"
shift $(( $# < 3 ? $# : 3 ))
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(read_obj read_off read_ply read_stl read_seg read_auto read_all mesh_create decompose write metrics render)
fi
work="${MDC_FUZZ_WORK:-$(mktemp -d /tmp/mdc-fuzz.XXXXXX)}"
mkdir -p "$work"

dict_of() {
  case "$1" in
    read_obj) echo obj ;; read_off) echo off ;; read_ply) echo ply ;;
    read_stl) echo stl ;; read_seg) echo seg ;; read_auto|read_all) echo auto ;;
    *) echo "" ;;
  esac
}

# The seed directories (read_all starts from every reader's seeds).
seeds_of() {
  local o
  if [ "$1" = read_all ]; then set -- read_obj read_off read_ply read_stl read_auto read_all; fi
  for o in "$@"; do
    [ -d "$here/corpus/$o" ] && printf '%s ' "$here/corpus/$o"
    [ -d "$here/regressions/$o" ] && printf '%s ' "$here/regressions/$o"
  done
}

run_one() {
  local t="$1" bin="$build/tests/fuzz/fuzz_$1" d args=()
  [ -x "$bin" ] || { echo "$t: $bin is missing (configure with -DMDC_BUILD_FUZZERS=ON)"; return 1; }
  mkdir -p "$work/$t/new"
  d="$(dict_of "$t")"
  [ -n "$d" ] && args+=("-dict=$here/dict/$d.dict")
  # -timeout: an input taking 25 s is a hang (the inputs are small);
  # -rss_limit_mb: the library's limits, not the machine, must stop growth
  # shellcheck disable=SC2086
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
    "$bin" -max_total_time="$secs" -timeout=25 -rss_limit_mb=2560 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$work/$t/" "${args[@]}" ${MDC_FUZZ_FLAGS:-} \
      "$work/$t/new" $(seeds_of "$t") >"$work/$t/log" 2>&1
}

status=0
running=0
declare -A pids
for t in "${targets[@]}"; do
  run_one "$t" &
  pids[$t]=$!
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
for t in "${targets[@]}"; do
  if ! wait "${pids[$t]}"; then status=1; fi
done

printf '%-12s %12s %8s %8s %8s  %s\n' target executions cov ft corpus result
for t in "${targets[@]}"; do
  log="$work/$t/log"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | grep -E 'cov:' | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  found=$(ls "$work/$t" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' || true)
  if [ -n "$found" ]; then
    result="FOUND: $(tr '\n' ' ' <<<"$found")"
    status=1
  elif ! grep -q 'Done [0-9]* runs' "$log"; then
    result="did not finish (see $log)"
    status=1
  else
    result="clean"
  fi
  printf '%-12s %12s %8s %8s %8s  %s\n' "$t" "${execs:--}" "${cov:--}" "${ft:--}" "${corp:--}" "$result"
done
if [ "$status" -ne 0 ]; then
  for t in "${targets[@]}"; do
    if ls "$work/$t" | grep -qE '^(crash|leak|timeout|oom)-'; then
      echo "---- $t: $work/$t/log"
      grep -E 'ERROR|SUMMARY|check failed|runtime error|#[0-9]+ 0x[0-9a-f]+ in [^ ]+ /' "$work/$t/log" | grep -v 'fuzzer::' | head -30
    fi
  done
fi
echo "work directory: $work"
exit "$status"
