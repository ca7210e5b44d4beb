/* The C API of cspz: read a compressed configuration space from memory on an embedded
 * controller. C99; no function throws.
 *
 *   size_t need;
 *   cspz_work_size(file, file_size, cache_bytes, &need, &err);
 *   void* work = my_static_pool(need);            // the caller owns the work memory
 *   cspz_reader* r;
 *   cspz_open(file, file_size, cache_bytes, work, need, &r, &err);
 *   cspz_value(r, angles, 6, CSPZ_LINEAR, &v, &err);
 *   cspz_is_free(r, angles, 6, &free, &err);
 *   cspz_close(r);                                 // then the work memory is the caller's again
 *
 * Memory: the block cache (the budget, rounded to whole blocks), its block map, the mask
 * blocks' classes, one decode scratch (the block decoders' working memory, sized for the
 * largest block whatever its contents: for the DCT codec's 8^6 blocks about 3.8 MB, of which a
 * decode touches what the block needs) and the reader's state live in the caller's work memory,
 * of the size cspz_work_size reports. The file's bytes are read in place and must outlive the
 * reader. Opening also keeps on the heap, until cspz_close, the parsed metadata and the block
 * index (about 24 bytes per block).
 *
 * Allocation after cspz_open: none for queries that succeed, on the raw codecs, the DCT and tt
 * field codecs and the coded mask codecs (tests/capi/capi_no_alloc_test.cpp, and for the DCT field and
 * the lossless mask tests/reader/no_alloc_test.cpp). The exception: a DCT block of more than
 * about 1.5 M voxels (a whole-axis file) whose coefficients outgrow the scratch's 32 MiB takes
 * the rest from the heap for that load. A failing query builds its error message on the heap.
 *
 * Threads: queries on one reader may run on many threads at once; their block loads take turns
 * at the one decode scratch. Errors: every fallible call
 * returns a cspz_status and, when `error` is not NULL, writes a one-line message into it.
 */
#ifndef CSPZ_CSPZ_H_
#define CSPZ_CSPZ_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cspz_status {
  CSPZ_OK = 0,
  CSPZ_INVALID_ARGUMENT = 1, /* bad angles, a null pointer, bad options */
  CSPZ_NOT_FOUND = 2,
  CSPZ_CORRUPTION = 3,  /* the file's bytes disagree with the format or a checksum */
  CSPZ_UNSUPPORTED = 4, /* a newer format or a codec this build does not know */
  CSPZ_IO_ERROR = 5,
  CSPZ_INTERNAL = 6,      /* a bug in cspz, or the heap ran out: what no other status says; never an abort */
  CSPZ_WORK_TOO_SMALL = 7 /* the work memory is smaller than cspz_work_size reports */
} cspz_status;

typedef enum cspz_interpolation {
  CSPZ_NEAREST = 0, /* the value of the nearest voxel */
  CSPZ_LINEAR = 1   /* multilinear over the free corners of the cell (see cspz/reader.h) */
} cspz_interpolation;

#define CSPZ_ERROR_CAPACITY 256
typedef struct cspz_error {
  char message[CSPZ_ERROR_CAPACITY]; /* NUL-terminated, cut to fit */
} cspz_error;

typedef struct cspz_reader cspz_reader;

/* The work memory cspz_open needs for this file and cache budget (0 keeps one block of each
 * section). Checks the file as cspz_open does. */
cspz_status cspz_work_size(const void* file, size_t file_size, size_t cache_bytes, size_t* work_size,
                           cspz_error* error);

/* Opens a file held in memory. `work` must hold work_size bytes, aligned to 64, and stay
 * untouched until cspz_close. */
cspz_status cspz_open(const void* file, size_t file_size, size_t cache_bytes, void* work, size_t work_size,
                      cspz_reader** reader, cspz_error* error);

/* Releases the reader; NULL is allowed. */
void cspz_close(cspz_reader* reader);

/* The number of joints (angles per query); 0 for NULL. */
int cspz_rank(const cspz_reader* reader);

/* The field at `angles_deg` (angle_count degrees, one per joint). */
cspz_status cspz_value(const cspz_reader* reader, const double* angles_deg, size_t angle_count,
                       cspz_interpolation interpolation, float* value, cspz_error* error);

/* Whether the voxel nearest to `angles_deg` is free: *is_free is 1 when free, 0 when forbidden. */
cspz_status cspz_is_free(const cspz_reader* reader, const double* angles_deg, size_t angle_count, int* is_free,
                         cspz_error* error);

/* "ok", "invalid argument", ... */
const char* cspz_status_name(cspz_status status);

#ifdef __cplusplus
}
#endif

#endif /* CSPZ_CSPZ_H_ */
