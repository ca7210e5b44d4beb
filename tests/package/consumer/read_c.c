/* Reads the file write_and_read wrote through the C API alone and checks every voxel against
 * the closed form of field.h. Usage: read_c FILE.cspz */
#include <stdio.h>
#include <stdlib.h>

#include "cspz/cspz.h"
#include "field.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  FILE* f = fopen(argv[1], "rb");
  if (f == NULL) return 1;
  static unsigned char bytes[1 << 20];
  const size_t size = fread(bytes, 1, sizeof bytes, f);
  fclose(f);
  cspz_error error;
  size_t work_size = 0;
  if (cspz_work_size(bytes, size, 0, &work_size, &error) != CSPZ_OK) return fprintf(stderr, "%s\n", error.message), 1;
  void* work = aligned_alloc(64, (work_size + 63) / 64 * 64);
  cspz_reader* reader = NULL;
  if (cspz_open(bytes, size, 0, work, work_size, &reader, &error) != CSPZ_OK)
    return fprintf(stderr, "%s\n", error.message), 1;
  int bad = cspz_rank(reader) != 3;
  for (int i = 0; i < kSamples[0]; ++i)
    for (int j = 0; j < kSamples[1]; ++j)
      for (int k = 0; k < kSamples[2]; ++k) {
        const double deg[3] = {consumer_angle(0, i), consumer_angle(1, j), consumer_angle(2, k)};
        float value = 0;
        int is_free = 0;
        if (cspz_value(reader, deg, 3, CSPZ_NEAREST, &value, &error) != CSPZ_OK ||
            cspz_is_free(reader, deg, 3, &is_free, &error) != CSPZ_OK)
          return fprintf(stderr, "%s\n", error.message), 1;
        if (is_free == consumer_forbidden(deg)) ++bad;
        if (is_free && fabs(value - consumer_field(deg)) > kMaxError * 1.0001) ++bad;
      }
  cspz_close(reader);
  free(work);
  printf("read_c: %d wrong\n", bad);
  return bad == 0 ? 0 : 1;
}
