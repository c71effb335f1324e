#!/usr/bin/env bash
# Sets up (packages, build) and runs the default test suite (everything not labelled slow;
# STRAND_TEST_EXCLUDE, a ctest -LE pattern, changes that).
set -euo pipefail
cd "$(dirname "$0")/.."
bash share/setup.sh
ctest --test-dir "${STRAND_BUILD_DIR:-build}" --output-on-failure -j"$(nproc)" -LE "${STRAND_TEST_EXCLUDE:-slow}"
