#!/usr/bin/env bash
# Set up (install what is missing), build the release preset and start ViewSeq Studio on the
# built-in synthetic campus. Extra arguments go to viewseq-studio.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
exec build/release/app/studio/viewseq-studio "$@"
