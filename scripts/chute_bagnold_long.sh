#!/bin/sh
# Long version of the thick-pile Bagnold check (docs/dem-chute.md; tests/dem/test_chute_bagnold.cpp,
# DISABLED_LongThickPileThreeSeeds): 538 grains, H = 20d, W = L = 5d, 24 deg, t_c = 1e-3 s, 30 s of flow
# (14 s spin-up, 16 s averaged in eight 2 s blocks) for seeds 1-3. Cost: 3 x 1.5e6 steps x 538 grains =
# 2.4e9 particle-steps, ~5 CPU-minutes on one core (single-threaded, nice -n 10).
# Run from the repository root; prints the test's [bagnold] lines and keeps the full log in
# ${1:-runs/chute_bagnold_long.log}. Results: docs/dem-chute-bagnold.md.
set -e
LOG=${1:-runs/chute_bagnold_long.log}
mkdir -p "$(dirname "$LOG")"
[ -x build/tests/dem_test_chute_bagnold ] || cmake --build build --target dem_test_chute_bagnold -j2
nice -n 10 build/tests/dem_test_chute_bagnold --gtest_also_run_disabled_tests \
  --gtest_filter='ChuteBagnold.DISABLED_LongThickPileThreeSeeds' > "$LOG" 2>&1 || status=$?
grep -E '^\[bagnold\]|OK|FAILED' "$LOG" | sed -E 's/(profile over [^:]*:).*/\1 (see the log)/'
exit ${status:-0}
