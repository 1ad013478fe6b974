// Entry point of the property tests. RapidCheck draws a fresh random seed per run unless
// RC_PARAMS says otherwise; the suite must be deterministic, so a fixed seed is set here
// when the caller did not choose one (RC_PARAMS="seed=... max_success=..." still wins,
// e.g. to reproduce a failure RapidCheck reported or to run a longer search).
#include <gtest/gtest.h>

#include <cstdlib>

int main(int argc, char** argv) {
  ::setenv("RC_PARAMS", "seed=20240601", /*overwrite=*/0);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
