#!/usr/bin/env bash
# Builds the "bench" CMake preset, runs tmtj_bench with repetitions (medians reported, JSON
# written) and regenerates docs/performance.md from the JSON.
#
#   scripts/bench.sh [--build-dir DIR] [--repetitions N] [--min-time S] [--filter REGEX]
#                    [--rt] [--no-build] [--no-doc] [--json-dir DIR]
#
#   --build-dir DIR   build directory (default: build/bench, the preset's own)
#   --repetitions N   repetitions of every benchmark (default 10); the doc reports medians
#   --min-time S      minimum time per repetition, seconds (default 0.2)
#   --filter REGEX    only the one-thread benchmarks matching REGEX (default: all of them)
#   --no-batch        skip the batches over 1 and 2 threads
#   --rt              also run under SCHED_FIFO (chrt -f 1, needs root), so other processes
#                     cannot preempt the benchmarks
#   --no-pin          do not pin (by default the one-thread benchmarks and the batches'
#                     one-thread cases run pinned to the last CPU with taskset, as the
#                     side-by-side comparisons in docs/performance.md are; the two-thread
#                     batches always run unpinned: they use both cores)
#   --no-build        use the existing binary
#   --no-doc          do not regenerate docs/performance.md
#   --json-dir DIR    where the JSON goes (default: the build directory)
#
# Two JSON files: the one-thread benchmarks (bench-single.json) and the batches over 1 and
# 2 threads (bench-batch.json: the one-thread and the two-thread cases run separately, so
# that the first can be pinned, then merged). The doc generator reads both.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build_dir="$root/build/bench"
reps=10
min_time=0.2
filter=""
rt=0
pin=1
do_build=1
do_doc=1
do_batch=1
json_dir=""

while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --repetitions) reps="$2"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --rt) rt=1; shift ;;
    --no-pin) pin=0; shift ;;
    --no-build) do_build=0; shift ;;
    --no-doc) do_doc=0; shift ;;
    --no-batch) do_batch=0; shift ;;
    --json-dir) json_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,28p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$build_dir" = /* ]] || build_dir="$root/$build_dir"
json_dir="${json_dir:-$build_dir}"
mkdir -p "$json_dir"

cd "$root"
if [[ $do_build -eq 1 ]]; then
  cmake --preset bench -B "$build_dir"
  cmake --build "$build_dir" --target tmtj_bench tmtj_cli
fi
bin="$build_dir/bench/tmtj_bench"
[[ -x "$bin" ]] || { echo "bench.sh: $bin not built" >&2; exit 1; }

prefix_single=()
prefix_batch=()
mode_parts=()
if [[ $rt -eq 1 ]]; then
  if [[ $(id -u) -eq 0 ]] && command -v chrt >/dev/null; then
    prefix_single=(chrt -f 1)
    prefix_batch=(chrt -f 1)
    mode_parts+=("SCHED_FIFO priority 1 (chrt -f 1)")
  else
    echo "bench.sh: --rt needs root and chrt; running at normal priority" >&2
  fi
fi
if [[ $pin -eq 1 ]]; then
  if command -v taskset >/dev/null; then
    last_cpu=$(( $(nproc) - 1 ))
    prefix_single+=(taskset -c "$last_cpu")
    mode_parts+=("one-thread benchmarks and the batches' one-thread cases pinned to CPU $last_cpu (taskset); the two-thread batches unpinned")
  else
    echo "bench.sh: taskset not found; running unpinned" >&2
  fi
fi
mode=""
for part in "${mode_parts[@]}"; do mode="${mode:+$mode; }$part"; done
mode="${mode:-plain (no priority change and no pinning)}"

# (Google Benchmark splits the context at commas: the mode has none.)
common=(--benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true
        --benchmark_min_time="$min_time" --benchmark_out_format=json
        --benchmark_context=tmtj_run_mode="$mode")
single_filter="${filter:-^(clock|law|law_x2|exp|tail|fullstep|closedloop|closedloop_ref|mujoco|closedform|plant)/}"

echo "== one-thread benchmarks ($reps repetitions) =="
"${prefix_single[@]}" "$bin" "${common[@]}" --benchmark_filter="$single_filter" \
  --benchmark_out="$json_dir/bench-single.json"
jsons=("$json_dir/bench-single.json")
if [[ $do_batch -eq 1 ]]; then
  echo "== batches on 1 thread, then on 2 ($reps repetitions) =="
  "${prefix_single[@]}" "$bin" "${common[@]}" --benchmark_filter='^batch/.*/threads:1/' \
    --benchmark_out="$json_dir/bench-batch-1.json"
  "${prefix_batch[@]}" "$bin" "${common[@]}" --benchmark_filter='^batch/.*/threads:2/' \
    --benchmark_out="$json_dir/bench-batch-2.json"
  # One file, the two runs' benchmarks in order (the first run's context).
  python3 - "$json_dir/bench-batch-1.json" "$json_dir/bench-batch-2.json" \
    "$json_dir/bench-batch.json" <<'PY'
import json, sys
with open(sys.argv[1], encoding="utf-8") as f:
    merged = json.load(f)
with open(sys.argv[2], encoding="utf-8") as f:
    merged["benchmarks"] += json.load(f)["benchmarks"]
with open(sys.argv[3], "w", encoding="utf-8") as f:
    json.dump(merged, f, indent=1)
PY
  rm -f "$json_dir/bench-batch-1.json" "$json_dir/bench-batch-2.json"
  jsons+=("$json_dir/bench-batch.json")
fi

# The whole `tmtj reproduce --no-plots` (28 simulations, CSVs, JSON, report), timed by
# hyperfine over repeated runs, on 1 and 2 threads.
cmd_json=()
cli="$build_dir/apps/tmtj"
if [[ $do_batch -eq 1 ]] && command -v hyperfine >/dev/null && [[ -x "$cli" ]]; then
  echo "== tmtj reproduce --no-plots (hyperfine) =="
  scratch="$(mktemp -d)"
  hyperfine --warmup 2 --runs "$(( reps > 5 ? reps * 2 : 10 ))" --style basic \
    --export-json "$json_dir/command.json" \
    "$cli reproduce --no-plots -j 1 --out $scratch/j1 --scenarios $root/scenarios/paper" \
    "$cli reproduce --no-plots -j 2 --out $scratch/j2 --scenarios $root/scenarios/paper"
  rm -rf "$scratch"
  cmd_json=(--command-json "$json_dir/command.json")
fi

if [[ $do_doc -eq 1 ]]; then
  python3 "$here/gen_performance_doc.py" "$root/docs/performance.md" "${jsons[@]}" \
    --notes "$here/performance_notes.md" "${cmd_json[@]}"
  echo "wrote docs/performance.md"
fi
