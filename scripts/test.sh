#!/usr/bin/env bash
# Set up (install what is missing), check formatting, build the dev preset (strict warnings)
# and run the whole test suite; tests that draw with OpenGL run under xvfb-run. Arguments go
# to the dev suite's ctest.
#
# Then the readers under AddressSanitizer + UndefinedBehaviorSanitizer: the asan preset built
# for the file-format readers of engine/io and engine/route only (core, geometry, io, route),
# which run their fuzz harnesses over every seed and kept finding (fuzz/<target>_replay) and
# the route tests. Not the whole engine suite under the sanitizers: a second build of the
# whole engine does not fit in CI's 45 minutes on two cores next to the dev build
# (docs/developing.md, "Fuzzing and sanitizers"). VIEWSEQ_TEST_ASAN=0 skips this stage.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
scripts/check-format.sh
cmake --preset dev
cmake --build --preset dev -j "$(nproc)"
export QT_QPA_PLATFORM=xcb
xvfb-run -a -s "-screen 0 1920x1200x24" ctest --preset dev -j "$(nproc)" "$@"

if [ "${VIEWSEQ_TEST_ASAN:-1}" != 0 ]; then
  readers=(colmap_binary colmap_text dataset_json gps_csv odometry_csv ply strecha_camera tum
           route_csv route_json routes_json)
  targets=(test_route)
  for r in "${readers[@]}"; do targets+=("fuzz_replay_$r"); done
  cmake --preset asan
  cmake --build --preset asan -j "$(nproc)" --target "${targets[@]}"
  pattern="^(route/.*|fuzz/($(IFS='|'; echo "${readers[*]}"))_replay)\$"
  ctest --preset asan -j "$(nproc)" -R "$pattern"
fi
