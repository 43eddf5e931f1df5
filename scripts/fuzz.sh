#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the readers (build-fuzz/, clang 14, ASan + UBSan) and runs
# each for N seconds from its seed corpus (tests/fuzz/make_seeds.py) plus what earlier runs kept
# (build-fuzz/corpus/<reader>/).
#
#   scripts/fuzz.sh [--seconds N] [--runs N] [--timeout S] [--only NAME[,NAME...]] [--no-build]
#
# --seconds caps each reader's run (default 10); --runs N stops a reader after N executions (the
# issue's long run: --runs 1000000 with a generous --seconds cap), whichever comes first.
# --timeout S: an input running longer is a hang (default 5 s of wall time; give a long run at
# low priority on a busy machine more, or the scheduler's pauses are reported as hangs).
# Prints a row per reader: executions, exec/s, seconds, corpus files, result (ok, crash, timeout,
# oom; a run stops at its first failure and the input is kept in build-fuzz/artifacts/<reader>/).
# Exit status 1 when any reader failed. Each run: -max_len (4096; 8192 for dataset folders),
# -rss_limit_mb=2048 (and a single allocation above it is an oom), -timeout per input (--timeout),
# -purge_allocator_interval=-1: libFuzzer purges the allocator every second once RSS passes half
# the limit (about 500k executions into a long run); the madvise calls and page faults that follow
# took 45 % of the CPU (strace: 10k madvise calls in 5 s; 14 % kernel time without the purge).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=10
runs=-1
timeout=5
only=""
build=1
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    *) echo "usage: scripts/fuzz.sh [--seconds N] [--runs N] [--timeout S] [--only NAME[,NAME...]]" \
         "[--no-build]" >&2
       exit 2 ;;
  esac
done
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds takes a whole number > 0" >&2; exit 2; }
[[ "$runs" == -1 || "$runs" =~ ^[1-9][0-9]*$ ]] ||
  { echo "fuzz.sh: --runs takes a whole number > 0" >&2; exit 2; }
[[ "$timeout" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --timeout takes a whole number > 0" >&2; exit 2; }

out="$root/build-fuzz"
if ((build)); then
  bash "$root/scripts/install_deps.sh" >/dev/null
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
  # -g puts the build folder into the hash; without this a second worktree never hits.
  export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
  mkdir -p "$out"
  cmake -S "$root" -B "$out" -G Ninja -DLINELOC_FUZZ=ON -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_COMPILER=clang-14 >"$out/cmake.log" 2>&1 || { cat "$out/cmake.log"; exit 1; }
  cmake --build "$out" -j "${LINELOC_JOBS:-$(nproc)}" >"$out/build.log" 2>&1 ||
    { tail -50 "$out/build.log"; exit 1; }
fi

readers=()
for bin in "$out"/fuzz/fuzz_*; do readers+=("$(basename "$bin" | sed 's/^fuzz_//')"); done
if [[ -n "$only" ]]; then
  IFS=, read -r -a wanted <<<"$only"
  for name in "${wanted[@]}"; do
    [[ -x "$out/fuzz/fuzz_$name" ]] ||
      { echo "fuzz.sh: no reader '$name'; readers: ${readers[*]}" >&2; exit 2; }
  done
  readers=("${wanted[@]}")
fi

rm -rf "$out/seeds"
python3 "$root/tests/fuzz/make_seeds.py" "$out/seeds"
printf '%-18s %12s %8s %8s %7s  %s\n' reader executions exec/s seconds corpus result
failed=0
for reader in "${readers[@]}"; do
  corpus="$out/corpus/$reader" artifacts="$out/artifacts/$reader" log="$out/logs/$reader.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  max_len=4096
  [[ "$reader" == dataset_* ]] && max_len=8192
  start=$(date +%s)
  set +e
  "$out/fuzz/fuzz_$reader" -max_total_time="$seconds" -runs="$runs" -max_len="$max_len" -rss_limit_mb=2048 \
    -purge_allocator_interval=-1 \
    -timeout="$timeout" -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" \
    "$out/seeds/$reader" >"$log" 2>&1
  status=$?
  set -e
  elapsed=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  result=ok
  if ((status != 0)); then
    failed=1
    if grep -q 'ERROR: libFuzzer: timeout' "$log"; then result=timeout
    elif grep -q 'ERROR: libFuzzer: out-of-memory\|malloc(.*) exceeds limit' "$log"; then result=oom
    else result=crash; fi
    result="$result ($(grep -o "$artifacts/[^ ]*" "$log" | tail -1))"
  fi
  printf '%-18s %12s %8s %8s %7s  %s\n' "$reader" "${execs:-?}" "${rate:-?}" "$elapsed" \
    "$(find "$corpus" -type f | wc -l)" "$result"
done
exit "$failed"
