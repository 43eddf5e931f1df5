#!/usr/bin/env bash
# The test command: install, build, run the whole suite through CTest.
# Real-data tests read LINELOC_DATA (default ../shared/data) and report themselves skipped
# without it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${LINELOC_JOBS:-$(nproc)}" --timeout 600
