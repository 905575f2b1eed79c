#!/usr/bin/env bash
# Set up (install what is missing), check formatting, build the dev preset (strict warnings)
# and run the whole test suite; tests that draw with OpenGL run under xvfb-run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
scripts/check-format.sh
cmake --preset dev
cmake --build --preset dev -j "$(nproc)"
export QT_QPA_PLATFORM=xcb
xvfb-run -a -s "-screen 0 1920x1200x24" ctest --preset dev -j "$(nproc)" "$@"
