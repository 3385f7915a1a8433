#!/usr/bin/env bash
# How long the page of meshdecomp --html takes to open and how many frames a
# second it draws, in headless Chromium with WebGL on the CPU (SwiftShader).
#   tests/gltf/viewer_bench.sh PAGE.html [RUNS=3] [WxH=1024x768]
# Each run starts Chromium with a fresh profile on PAGE.html#bench, waits
# for the page's "bench" console line (open time from navigation start to
# the first frame drawn; frames a second over 4 s of full frames and 4 s of
# the frames drawn while the model moves), and stops that Chromium. Prints
# every run and the medians. A measurement, not a test: it never fails for
# being slow. docs/viewer.md quotes its figures.
set -euo pipefail
page=$(realpath "$1"); runs=${2:-3}; size=${3:-1024x768}
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || { echo "chromium is not installed"; exit 77; }
# beside the page, not in /tmp, which other jobs on a shared machine may sweep
work=$(mktemp -d "$(dirname "$page")/viewer_bench.XXXXXX"); trap 'rm -rf "$work"' EXIT
for ((i = 1; i <= runs; ++i)); do
  rm -rf "$work/profile"
  "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --enable-unsafe-swiftshader --use-angle=swiftshader --user-data-dir="$work/profile" \
    --window-size="${size/x/,}" --enable-logging=stderr --v=0 "file://$page#bench" 2>"$work/log" >/dev/null &
  pid=$!
  for ((t = 0; t < 600; ++t)); do
    grep -aq 'bench open_ms=[0-9]' "$work/log" && break
    sleep 1
  done
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  line=$(grep -ao 'bench open_ms=[0-9][^"]*' "$work/log" | head -1 || true)
  [ -n "$line" ] || { echo "run $i: no result; the browser's log:"; tail -5 "$work/log"; continue; }
  echo "run $i: ${line#bench }"
  echo "${line#bench }" >>"$work/results"
done
[ -s "$work/results" ] || exit 1
median() { tr ' ' '\n' <"$work/results" | grep "^$1=" | cut -d= -f2 | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "median of $(wc -l <"$work/results") runs: open_ms=$(median open_ms) fps_full=$(median fps_full) fps_moving=$(median fps_moving)"
