#!/usr/bin/env bash
# Wall time and peak memory of `gpm snapshot` and `gpm export arc`, side by side in one
# run (scripts/bench runs it after gpm_bench; the figures go into BENCHMARKS.md).
#   tests/bench/bench_export.sh GPM [ARC_DIR] [RUNS]
# GPM is the gpm executable; ARC_DIR the 800-task corpus (default: $GPM_ARC_DIR, else
# ../shared/data/arc beside the checkout); RUNS the single snapshots timed (default 15).
# "Before" for the batch is what a user had to do without `gpm export`: one
# `gpm snapshot` process per test input.
set -euo pipefail
gpm=$(realpath "$1")
here=$(cd "$(dirname "$0")/../.." && pwd)
arc=${2:-${GPM_ARC_DIR:-$here/../shared/data/arc}}
runs=${3:-15}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export GPM_STORE=$work/store.sqlite

median() { sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
max() { sort -n | tail -1; }
# Runs a command under /usr/bin/time; appends "seconds max_rss_kib" to file $1.
timed() {
  local out=$1
  shift
  /usr/bin/time -f "%e %M" -o "$work/time" "$@" >"$work/stdout" 2>"$work/stderr" || {
    echo "failed: $*" >&2
    cat "$work/stderr" >&2
    return 1
  }
  cat "$work/time" >>"$out"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "gpm: $("$gpm" --version)"

# 1. One snapshot of an ARC task at 1280x800, process start to PNG on disk, with each
# offscreen renderer (GPM_OFFSCREEN; the default is the software rasteriser).
for renderer in software osmesa egl; do
  : >"$work/single-$renderer"
  for _ in $(seq "$runs"); do
    GPM_OFFSCREEN=$renderer timed "$work/single-$renderer" "$gpm" snapshot --view arc --arc-dir "$arc" --task 007bbfb7 \
      --out "$work/single.png"
  done
  GPM_OFFSCREEN=$renderer "$gpm" snapshot --view arc --arc-dir "$arc" --task 007bbfb7 --out "$work/single.png" \
    --timings 2>&1 | tail -1
  printf 'snapshot 007bbfb7, %s: median %s s, peak %s MiB (%s runs)\n' "$renderer" \
    "$(cut -d' ' -f1 "$work/single-$renderer" | median)" \
    "$(cut -d' ' -f2 "$work/single-$renderer" | max | awk '{ printf "%.1f", $1 / 1024 }')" "$runs"
done
cp "$work/single-software" "$work/single"

# 1b. Side by side: headless Chromium screenshotting the same task drawn as HTML
# (tests/bench/arc_task_html.py), at the same size, the same number of runs.
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$chromium" ]; then
  python3 "$here/tests/bench/arc_task_html.py" "$arc/training/007bbfb7.json" "$work/task.html"
  : >"$work/chromium"
  for _ in $(seq "$runs"); do
    timed "$work/chromium" "$chromium" --headless --no-sandbox --disable-gpu --hide-scrollbars \
      --user-data-dir="$work/chromium-profile" --window-size=1280,800 --screenshot="$work/chromium.png" \
      "file://$work/task.html"
  done
  ours=$(cut -d' ' -f1 "$work/single" | median)
  theirs=$(cut -d' ' -f1 "$work/chromium" | median)
  printf 'headless Chromium %s, same task as HTML: median %s s, peak %s MiB (largest process); gpm snapshot is %.1fx faster\n' \
    "$("$chromium" --version 2>/dev/null | awk '{ print $2 }')" "$theirs" \
    "$(cut -d' ' -f2 "$work/chromium" | max | awk '{ printf "%.1f", $1 / 1024 }')" "$(echo "$theirs / $ours" | bc -l)"
else
  echo "headless Chromium: not installed (scripts/bench export installs it), so not compared"
fi

# 2. A stored run over the corpus (builtin:identity: no server), whose answers are shown.
"$gpm" eval arc --arc-dir "$arc" --model builtin:identity --quiet >/dev/null || true
# 3. The first 40 tasks: one snapshot process per test input, against one export.
tasks=$(cd "$arc/training" && printf '%s\n' *.json | sed -n '1,40{s/\.json$//;p}' | paste -sd,)
: >"$work/loop"
pairs=$(python3 -c "
import json, sys
for id in sys.argv[2].split(','):
    for t in range(len(json.load(open(sys.argv[1] + '/training/' + id + '.json'))['test'])): print(id, t)" "$arc" "$tasks")
start=$(date +%s.%N)
while read -r id t; do
  timed "$work/loop" "$gpm" snapshot --view arc --arc-dir "$arc" --task "$id" --test "$t" --run last \
    --out "$work/loop-$id-$t.png"
done <<<"$pairs"
loop_s=$(echo "$(date +%s.%N) - $start" | bc)
images=$(wc -l <"$work/loop")
printf 'before, 40 tasks (%s images), one gpm snapshot each, sequential: %.2f s, %.1f images/s\n' \
  "$images" "$loop_s" "$(echo "$images / $loop_s" | bc -l)"
for jobs in 1 2; do
  : >"$work/batch"
  rm -rf "$work/out40"
  timed "$work/batch" "$gpm" export arc --arc-dir "$arc" --run last --tasks "$tasks" --jobs "$jobs" \
    --out-dir "$work/out40" --quiet
  printf 'export, 40 tasks, --jobs %s: %s s, peak %s MiB per process (%s)\n' "$jobs" "$(cut -d' ' -f1 "$work/batch")" \
    "$(cut -d' ' -f2 "$work/batch" | awk '{ printf "%.1f", $1 / 1024 }')" "$(tail -1 "$work/stdout")"
done

# 4. Every test input of the corpus with the run's answers, --jobs 2, each renderer, and the sheet.
for renderer in software osmesa; do
  : >"$work/all.time"
  rm -rf "$work/all"
  GPM_OFFSCREEN=$renderer timed "$work/all.time" "$gpm" export arc --arc-dir "$arc" --run last --jobs 2 \
    --out-dir "$work/all" --quiet
  printf 'export, all tasks, --jobs 2, %s: %s s, peak %s MiB per process: %s\n' "$renderer" \
    "$(cut -d' ' -f1 "$work/all.time")" "$(cut -d' ' -f2 "$work/all.time" | awk '{ printf "%.1f", $1 / 1024 }')" \
    "$(tail -1 "$work/stdout")"
done
: >"$work/sheet"
rm -rf "$work/all"
timed "$work/sheet" "$gpm" export arc --arc-dir "$arc" --run last --jobs 2 --out-dir "$work/all" \
  --sheet "$work/sheet.png" --quiet
printf 'the same with --sheet: %s s, peak %s MiB (the parent holds the sheet), sheet %s\n' "$(cut -d' ' -f1 "$work/sheet")" \
  "$(cut -d' ' -f2 "$work/sheet" | awk '{ printf "%.1f", $1 / 1024 }')" "$(file -b "$work/sheet.png" | cut -d, -f2)"
