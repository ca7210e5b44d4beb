#include "cspz/field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cspz/space.h"

namespace cspz {
namespace {

SampledSpace small_space() {
  SampledSpace s;
  s.grid = Grid::make({{0, 10, 2}, {0, 20, 3}}).value();
  s.field = {1, -4, 2, 3, 0.5f, -1};
  s.forbidden = {0, 1, 0, 0, 0, 1};
  return s;
}

TEST(SampledSpace, FractionAndScale) {
  const SampledSpace s = small_space();
  EXPECT_TRUE(s.validate().is_ok());
  EXPECT_DOUBLE_EQ(s.forbidden_fraction(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.max_abs_free(), 3.0);  // -4 sits at a forbidden voxel
}

TEST(SampledSpace, NonFiniteOnlyMattersWhereFree) {
  SampledSpace s = small_space();
  s.field[1] = NAN;  // forbidden: accepted
  EXPECT_TRUE(s.validate().is_ok());
  s.field[3] = INFINITY;  // free voxel [1, 0]
  const Status st = s.validate();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("[1, 0]"), std::string::npos) << st.message();
}

TEST(SampledSpace, ShapeAndMaskValuesChecked) {
  SampledSpace s = small_space();
  s.forbidden.pop_back();
  EXPECT_FALSE(s.validate().is_ok());
  s = small_space();
  s.forbidden[2] = 7;
  EXPECT_FALSE(s.validate().is_ok());
}

TEST(InMemorySpace, AnswersFromTheArrays) {
  const SampledSpace s = small_space();
  const InMemorySpace view(s);
  float v = 0;
  bool free = true;
  ASSERT_TRUE(view.value_at(Coord{1, 1}, &v).is_ok());
  EXPECT_EQ(v, 0.5f);
  ASSERT_TRUE(view.is_free_at(Coord{0, 1}, &free).is_ok());
  EXPECT_FALSE(free);
}

}  // namespace
}  // namespace cspz
