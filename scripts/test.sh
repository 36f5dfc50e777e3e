#!/bin/bash
# The test suite as CI runs it (README "The two commands"; .ci/run). Run after
# scripts/setup.sh, which installs the packages and builds build/.
#   1. the default suite on build/: every test not labelled slow;
#   2. the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer, in
#      build-asan/ (-O1 -g), where any sanitizer report fails the run.
# Both builds treat every compiler warning (-Wall -Wextra) as an error
# (TIDALFRAG_WERROR: build/ from scripts/setup.sh, build-asan/ here), so CI fails on a
# new warning at -O3 and at -O1 alike.
# Exits non-zero if either part fails; both parts always run.
# TIDALFRAG_TEST_SKIP_ASAN=1 skips part 2 (quick local runs only).
set -uo pipefail
cd "$(dirname "$0")/.."

jobs=$(nproc 2>/dev/null || echo 2)
status=0

echo "test: [1/2] ctest -LE slow on build/"
ctest --test-dir build -LE slow --output-on-failure -j2 || status=1

if [ "${TIDALFRAG_TEST_SKIP_ASAN:-0}" = 1 ]; then
  echo "test: [2/2] skipped (TIDALFRAG_TEST_SKIP_ASAN=1)"
  exit $status
fi

echo "test: [2/2] unit tests under ASan+UBSan on build-asan/"
# Build only what the unit-labelled tests run: the executables named in build/'s
# unit tests, plus the command line (the cli.* tests call it by path).
targets=$(ctest --test-dir build -L unit -N -V 2>/dev/null |
          sed -n 's|^.*Test command: \([^ ]*\).*$|\1|p' |
          grep "/build/" | xargs -r -n1 basename | sort -u | tr '\n' ' ')
targets="$targets tidalfrag"
mkdir -p build-asan
log=build-asan/build.log
if ! { cmake -S . -B build-asan -DTIDALFRAG_SANITIZE=ON -DTIDALFRAG_WERROR=ON -DTIDALFRAG_BUILD_BENCH=OFF -DTIDALFRAG_MPI=OFF \
         -DCMAKE_BUILD_TYPE=RelWithDebInfo \
         -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" &&
       cmake --build build-asan -j"$jobs" --target $targets; } > "$log" 2>&1; then
  tail -50 "$log"
  echo "test: the ASan build failed (log: $log)"
  exit 1
fi
# halt_on_error + -fno-sanitize-recover=undefined (CMakeLists.txt): the first report
# aborts the test, so it fails instead of scrolling past.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --test-dir build-asan -L unit --output-on-failure -j2 || status=1

[ $status -eq 0 ] && echo "test: all passed" || echo "test: FAILED"
exit $status
