#!/usr/bin/env bash
# Runs the whole test suite through CTest, every kernel test on every OpenCL device
# present. PoCL exposes only its `pthread` driver unless told otherwise; its `basic`
# driver (one work-item at a time, different code generation) is added so every kernel is
# checked on two very different devices. Set POCL_DEVICES yourself to choose others.
# Then, unless CLSHADE_QUICK=1, two more checks of bad input (docs/RELIABILITY.md): the
# loader fuzzed for 60 s (scripts/fuzz.sh) and the host tests plus one kernel test per pass
# under AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh). Together about
# 7 more minutes on 2 cores, most of it building with clang into build-fuzz/ and build-sanitize/.
# Run scripts/setup.sh first (it installs the packages and configures build/).
set -euo pipefail
cd "$(dirname "$0")/.."

export POCL_DEVICES="${POCL_DEVICES:-pthread basic}"
# OMP_PROC_BIND pins PoCL's worker threads to one CPU (measured 2x slower).
unset OMP_PROC_BIND

if [ ! -f build/CMakeCache.txt ]; then
  echo "test: build/ is not configured; run scripts/setup.sh first" >&2
  exit 1
fi
cmake --build build -j"$(nproc)"
# CTest rediscovers a test binary's (device-parameterised) tests only when the binary is newer
# than its cached list: a list made by an earlier ctest under other POCL_DEVICES would stay.
rm -f build/tests/*_tests.cmake
ctest --test-dir build --output-on-failure -j"$(nproc)"

if [ "${CLSHADE_QUICK:-0}" != 1 ]; then
  scripts/fuzz.sh 60
  scripts/sanitize.sh
fi
