#!/usr/bin/env bash
# Installs the Debian packages (scripts/install_deps.sh), then configures and builds lineloc in
# build/ with Ninja and ccache. Extra arguments go to CMake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install_deps.sh"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
# The user's ccache (default location) so rebuilds of any clone on this machine are fast.
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
jobs="${LINELOC_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >"$root/build.cmake.log" 2>&1 ||
  { cat "$root/build.cmake.log"; exit 1; }
cmake --build "$root/build" -j "$jobs"
