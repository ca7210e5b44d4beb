// No function of the C API throws (cspz.h): an exception inside the library, here std::bad_alloc
// from a heap that has run out (a replaced global operator new told to fail), comes back as
// CSPZ_INTERNAL with a message, never through the caller's C code.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "alloc_counter.h"
#include "cspz/cspz.h"
#include "test_space.h"

namespace cspz {
namespace {

using test::g_fail_allocations;

// The heap fails while one of these lives.
struct HeapRunsOut {
  HeapRunsOut() { g_fail_allocations.store(true); }
  ~HeapRunsOut() { g_fail_allocations.store(false); }
};

TEST(CapiNoThrow, AnExceptionInsideAQueryIsAnInternalStatus) {
  const SampledSpace s = test::irregular_space({{-90, 90, 9}, {-90, 90, 8}, {-45, 45, 7}});
  const auto file = test::pack(s, {3, 3, 3}, {4, 2, 7});
  cspz_error err;
  size_t need = 0;
  ASSERT_EQ(cspz_work_size(file.data(), file.size(), 0, &need, &err), CSPZ_OK) << err.message;
  void* work = std::aligned_alloc(64, (need + 63) / 64 * 64);
  cspz_reader* r = nullptr;
  ASSERT_EQ(cspz_open(file.data(), file.size(), 0, work, need, &r, &err), CSPZ_OK) << err.message;
  // Out-of-range angles: the query fails, and its message is built on the heap.
  const double bad[3] = {500, 0, 0};
  float v = 0;
  int is_free = 0;
  {
    HeapRunsOut heap;  // (what the test checks here allocates nothing when it passes)
    EXPECT_EQ(cspz_value(r, bad, 3, CSPZ_NEAREST, &v, &err), CSPZ_INTERNAL);
    EXPECT_STREQ(err.message, "internal error: out of memory");
    err.message[0] = '\0';
    EXPECT_EQ(cspz_is_free(r, bad, 3, &is_free, &err), CSPZ_INTERNAL);
    EXPECT_STREQ(err.message, "internal error: out of memory");
    err.message[0] = '\0';
    EXPECT_EQ(cspz_work_size(file.data(), file.size(), 0, &need, &err), CSPZ_INTERNAL);
    EXPECT_STREQ(err.message, "internal error: out of memory");
  }
  // With the heap back, the same query fails as it should, and a good one answers.
  EXPECT_EQ(cspz_value(r, bad, 3, CSPZ_NEAREST, &v, &err), CSPZ_INVALID_ARGUMENT);
  EXPECT_NE(std::string(err.message).find("angle 1"), std::string::npos) << err.message;
  const double good[3] = {0, 0, 0};
  EXPECT_EQ(cspz_is_free(r, good, 3, &is_free, &err), CSPZ_OK) << err.message;
  cspz_close(r);
  std::free(work);
}

}  // namespace
}  // namespace cspz
