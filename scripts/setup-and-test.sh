#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine (as root): install what is missing, build
# and run every test (Release), then build and run the unit tests under ASan + UBSan.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc)

echo "== Release build and tests"
"$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure --parallel "$jobs" --timeout 600

echo "== ASan + UBSan build and unit tests"
cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHULLOPT_SANITIZE=ON \
  -DHULLOPT_BUILD_BENCH=OFF >/dev/null
cmake --build "$root/build-asan" --parallel "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# OCCT leaks a little at start-up (docs/iges.md); its suppression summary must not mix into output.
export LSAN_OPTIONS=print_suppressions=0
ctest --test-dir "$root/build-asan" --output-on-failure --parallel "$jobs" --timeout 900 --label-exclude slow
