#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine (as root): install what is missing, build, and run
# the most complete pipeline that exists today on the project's own example data.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" -DHULLOPT_BUILD_TESTS=OFF
exec "$root/examples/run-main.sh"
