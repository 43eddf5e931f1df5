#!/usr/bin/env bash
# The test command: install, build, run the whole suite through CTest.
# Real-data tests read LINELOC_DATA (default ../shared/data) and report themselves skipped
# without it.
#
#   scripts/test.sh              Release build in build/, every test.
#   scripts/test.sh --sanitize   ASan + UBSan build in build-asan/ (gcc, -O1, halt on the first
#                                error, leaks checked), the suite without the Python module and
#                                the installed-package test (an uninstrumented interpreter or
#                                consumer cannot load ASan libraries). docs/limits.md has its
#                                last result and time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${LINELOC_JOBS:-$(nproc)}"
if [[ "${1:-}" != "--sanitize" ]]; then
  bash "$root/scripts/build.sh"
  cd "$root/build"
  ctest --output-on-failure -j "$jobs" --timeout 600
  exit 0
fi

bash "$root/scripts/install_deps.sh"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"  # -g1 would put the folder into the hash
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
mkdir -p "$root/build-asan"
cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELEASE=-O1 -g1 -DNDEBUG" \
  "-DCMAKE_CXX_FLAGS=$san" "-DCMAKE_C_FLAGS=$san" \
  "-DCMAKE_EXE_LINKER_FLAGS=$san" "-DCMAKE_SHARED_LINKER_FLAGS=$san" \
  -DLINELOC_BUILD_PYTHON=OFF -DLINELOC_BUILD_BENCH=OFF >"$root/build-asan/cmake.log" 2>&1 ||
  { cat "$root/build-asan/cmake.log"; exit 1; }
cmake --build "$root/build-asan" -j "$jobs"
cd "$root/build-asan"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer_suppressions/lsan.txt:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Tests that open a real GLFW window under Xvfb: Mesa unloads its GLX driver before LeakSanitizer
# reports, so the driver's few kept bytes (2 x 56) show unsymbolized and no suppression can name
# them. Those run with ASan and UBSan but without the leak check; everything else checks leaks.
windows='GlfwWindow\.|GuiWindow\.RunsUnderXvfb|GuiScript\.ArrowKeysInAWindowUnderXvfb'
ctest --output-on-failure -j "$jobs" --timeout 1800 -LE 'package|python' -E "$windows"
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
  ctest --output-on-failure -j "$jobs" --timeout 1800 -LE 'package|python' -R "$windows"
