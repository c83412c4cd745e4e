// ILLUM_ASSERT (core/assert.h): what a failure says, and that a release
// build neither evaluates nor keeps the check.
#include <gtest/gtest.h>

#include "core/assert.h"

namespace {

TEST(Assert, FailureAbortsNamingFileLineConditionAndMessage) {
#ifdef NDEBUG
  GTEST_SKIP() << "ILLUM_ASSERT is compiled out with NDEBUG";
#else
  const int tiles = 3;
  EXPECT_DEATH(ILLUM_ASSERT(tiles < 2, "a tile of the grid"),
               "test_assert\\.cpp:[0-9]+: assertion failed: tiles < 2: a tile of the grid");
#endif
}

TEST(Assert, ConditionIsEvaluatedOnceWithoutNdebugAndNeverWith) {
  int evaluations = 0;
  ILLUM_ASSERT(++evaluations > 0, "counts its evaluations");
#ifdef NDEBUG
  EXPECT_EQ(evaluations, 0);
#else
  EXPECT_EQ(evaluations, 1);
#endif
}

}  // namespace
