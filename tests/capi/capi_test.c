/* The C API used from C: open a file in memory with caller-owned work memory, query every
 * voxel and compare with the closed form the file was written from (test::irregular_space in
 * tests/reader/test_space.h), then the errors. Usage: capi_test FILE.cspz */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cspz/cspz.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

/* The grid of write_fixture.cpp: (min, max, samples) per axis. */
static const double kMin[3] = {-90, -60, 0}, kMax[3] = {90, 60, 45};
static const int kSamples[3] = {7, 5, 4};

static float field_at(int64_t i) { return (float)(sin(0.37 * (double)i) * 3.0 + 0.001 * (double)i); }
static int forbidden_at(int64_t i) {
  const uint64_t h = ((uint64_t)i + 1) * 0x9E3779B97F4A7C15ull;
  return (h >> 60) < 5;
}

static unsigned char* read_file(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  unsigned char* bytes;
  long n;
  if (f == NULL) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  bytes = (unsigned char*)malloc((size_t)n);
  if (bytes != NULL && fread(bytes, 1, (size_t)n, f) != (size_t)n) {
    free(bytes);
    bytes = NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return bytes;
}

static void* aligned_work(size_t n) {
  void* p = NULL;
  return posix_memalign(&p, 64, n) == 0 ? p : NULL;
}

int main(int argc, char** argv) {
  size_t size = 0, need = 0;
  unsigned char* file;
  void* work;
  cspz_reader* r = NULL;
  cspz_error err;
  int i0, i1, i2;
  if (argc != 2 || (file = read_file(argv[1], &size)) == NULL) {
    fprintf(stderr, "usage: capi_test FILE.cspz\n");
    return 2;
  }

  CHECK(cspz_work_size(file, size, 0, &need, &err) == CSPZ_OK);
  CHECK(need > 0);
  work = aligned_work(need);
  /* Too little work memory is refused with a message giving the size needed. */
  CHECK(cspz_open(file, size, 0, work, need - 1, &r, &err) == CSPZ_WORK_TOO_SMALL);
  CHECK(strstr(err.message, "smaller than") != NULL);
  CHECK(r == NULL);
  CHECK(cspz_open(file, size, 0, work, need, &r, &err) == CSPZ_OK);
  CHECK(r != NULL && cspz_rank(r) == 3);

  for (i0 = 0; i0 < kSamples[0]; ++i0) {
    for (i1 = 0; i1 < kSamples[1]; ++i1) {
      for (i2 = 0; i2 < kSamples[2]; ++i2) {
        const int idx[3] = {i0, i1, i2};
        const int64_t flat = ((int64_t)i0 * kSamples[1] + i1) * kSamples[2] + i2;
        double q[3];
        float v = 0, lin = 0;
        int is_free = -1, a;
        for (a = 0; a < 3; ++a) {
          q[a] = idx[a] == kSamples[a] - 1 ? kMax[a] : kMin[a] + idx[a] * (kMax[a] - kMin[a]) / (kSamples[a] - 1);
        }
        CHECK(cspz_value(r, q, 3, CSPZ_NEAREST, &v, &err) == CSPZ_OK);
        CHECK(memcmp(&v, &(float){field_at(flat)}, sizeof v) == 0);
        CHECK(cspz_value(r, q, 3, CSPZ_LINEAR, &lin, NULL) == CSPZ_OK);
        CHECK(lin == v);
        CHECK(cspz_is_free(r, q, 3, &is_free, &err) == CSPZ_OK);
        CHECK(is_free == !forbidden_at(flat));
      }
    }
  }

  {
    const double two[2] = {0, 0}, nan3[3] = {0, NAN, 0}, far[3] = {0, 0, 46};
    float v;
    int is_free;
    CHECK(cspz_value(r, two, 2, CSPZ_NEAREST, &v, &err) == CSPZ_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "expected 3 angles, got 2") != NULL);
    CHECK(cspz_is_free(r, nan3, 3, &is_free, &err) == CSPZ_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "NaN") != NULL);
    CHECK(cspz_value(r, far, 3, CSPZ_LINEAR, &v, &err) == CSPZ_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "outside") != NULL);
    CHECK(cspz_value(r, far, 3, (cspz_interpolation)7, &v, &err) == CSPZ_INVALID_ARGUMENT);
    CHECK(cspz_value(NULL, far, 3, CSPZ_NEAREST, &v, NULL) == CSPZ_INVALID_ARGUMENT);
  }
  cspz_close(r);

  /* A truncated file is refused by name of the problem. */
  CHECK(cspz_work_size(file, size / 2, 0, &need, &err) == CSPZ_CORRUPTION);
  CHECK(strlen(err.message) > 0);
  CHECK(strcmp(cspz_status_name(CSPZ_CORRUPTION), "corruption") == 0);

  free(work);
  free(file);
  if (failures != 0) fprintf(stderr, "capi_test: %d checks failed\n", failures);
  return failures == 0 ? 0 : 1;
}
