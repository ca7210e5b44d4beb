#include "cspz/status.h"

#include <gtest/gtest.h>

namespace cspz {
namespace {

Result<int> parse_positive(int v) {
  if (v <= 0) return Status::invalid_argument("need a positive number, got " + std::to_string(v));
  return v;
}

Status twice(int v, int* out) {
  CSPZ_ASSIGN_OR_RETURN(int x, parse_positive(v));
  *out = 2 * x;
  return Status::ok();
}

TEST(Status, OkAndErrors) {
  EXPECT_TRUE(Status::ok().is_ok());
  Status s = Status::corruption("block 3 at byte 17: checksum mismatch");
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(s.to_string(), "corruption: block 3 at byte 17: checksum mismatch");
  EXPECT_EQ(s.with_context("map.cspz").message(), "map.cspz: block 3 at byte 17: checksum mismatch");
  EXPECT_TRUE(Status::ok().with_context("x").is_ok());
}

TEST(Status, ExitCodes) {
  EXPECT_EQ(exit_code_for(Status::ok()), 0);
  EXPECT_EQ(exit_code_for(Status::invalid_argument("x")), 2);
  EXPECT_EQ(exit_code_for(Status::not_found("x")), 2);
  EXPECT_EQ(exit_code_for(Status::corruption("x")), 2);
  EXPECT_EQ(exit_code_for(Status::unsupported("x")), 2);
  EXPECT_EQ(exit_code_for(Status::io_error("x")), 1);
  EXPECT_EQ(exit_code_for(Status::internal("x")), 1);
}

TEST(Result, ValueOrStatusPropagates) {
  int out = 0;
  EXPECT_TRUE(twice(4, &out).is_ok());
  EXPECT_EQ(out, 8);
  Status s = twice(-1, &out);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "need a positive number, got -1");
  EXPECT_EQ(out, 8);
}

}  // namespace
}  // namespace cspz
