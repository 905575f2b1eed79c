#!/usr/bin/env bash
# Builds the libFuzzer harnesses (the fuzz preset: clang, AddressSanitizer +
# UndefinedBehaviorSanitizer) and runs one or all of them, each for SECONDS (default 60),
# seeded from tests/fuzz/seeds/<target>/. Findings (crashes, leaks, UB, a non-viewseq
# exception escaping a reader) are written to build/fuzz/findings/<target>/ and make the
# script fail; each must become a regression test.
#   scripts/fuzz.sh                 # every target, 60 s each
#   scripts/fuzz.sh ply 600         # one target for ten minutes
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
target="${1:-all}"
seconds="${2:-60}"
cmake --preset fuzz > /dev/null
if [ "$target" = all ]; then
  mapfile -t targets < <(ls tests/fuzz/*_fuzzer.cc | sed 's|.*/||; s|_fuzzer.cc$||')
else
  targets=("$target")
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build build/fuzz -j "$(nproc)" --target "${build_targets[@]}"
# The harnesses write each input to a file under the temporary folder: on a disk that made a
# fuzzer wait for writes most of the time (28 % of a core); a tmpfs keeps it busy.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then
  export TMPDIR=/dev/shm
fi
status=0
for t in "${targets[@]}"; do
  corpus="build/fuzz/corpus/$t"
  findings="build/fuzz/findings/$t"
  mkdir -p "$corpus" "$findings"
  seeds="tests/fuzz/seeds/$t"
  echo "fuzz $t: ${seconds} s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build/fuzz/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" "$seeds" \
      > "build/fuzz/$t.log" 2>&1; then
    echo "fuzz $t: FINDING (see build/fuzz/$t.log and $findings/)" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "build/fuzz/$t.log" | tail -2 || true
done
exit $status
