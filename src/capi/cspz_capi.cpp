// The C API (include/cspz/cspz.h) over cspz::Reader. The reader's cache takes its memory from
// a monotonic arena over the caller's work memory that cannot grow past it.
#include "cspz/cspz.h"

#include <cstdio>
#include <cstring>
#include <memory_resource>
#include <new>

#include "cspz/reader.h"

struct cspz_reader {
  explicit cspz_reader(void* arena, size_t arena_bytes)
      : memory(arena, arena_bytes, std::pmr::null_memory_resource()) {}
  std::pmr::monotonic_buffer_resource memory;  // over the work memory past this struct
  std::unique_ptr<cspz::Reader> reader;
};

namespace {

// One decode scratch: a controller's work memory holds one (each is sized for the largest
// block); queries on several threads take turns at block loads.
cspz::ReaderOptions options_for(size_t cache_bytes) { return {.cache_bytes = cache_bytes, .decode_scratches = 1}; }

constexpr size_t kWorkAlignment = 64;
constexpr size_t kHeadBytes = (sizeof(cspz_reader) + kWorkAlignment - 1) / kWorkAlignment * kWorkAlignment;

cspz_status status_of(cspz::StatusCode code) {
  switch (code) {
    case cspz::StatusCode::kOk:
      return CSPZ_OK;
    case cspz::StatusCode::kInvalidArgument:
      return CSPZ_INVALID_ARGUMENT;
    case cspz::StatusCode::kNotFound:
      return CSPZ_NOT_FOUND;
    case cspz::StatusCode::kCorruption:
      return CSPZ_CORRUPTION;
    case cspz::StatusCode::kUnsupported:
      return CSPZ_UNSUPPORTED;
    case cspz::StatusCode::kIOError:
      return CSPZ_IO_ERROR;
    case cspz::StatusCode::kInternal:
      return CSPZ_INTERNAL;
  }
  return CSPZ_INTERNAL;
}

// A C enum argument as the int a C caller passed: C allows any int value in an enum, C++ only
// those of its enumerators' range, so reading an out-of-range one as the enum is undefined in
// C++ (clang's -fsanitize=enum reports it). Its bytes are read instead, never the enum itself.
template <typename E>
int c_enum_value(const E* e) {
  static_assert(sizeof(E) == sizeof(int));
  int v;
  std::memcpy(&v, e, sizeof v);
  return v;
}

cspz_status fail(cspz_error* error, cspz_status status, const char* message) {
  if (error != nullptr) std::snprintf(error->message, CSPZ_ERROR_CAPACITY, "%s", message);
  return status;
}

cspz_status report(const cspz::Status& st, cspz_error* error) {
  if (st.is_ok()) {
    if (error != nullptr) error->message[0] = '\0';
    return CSPZ_OK;
  }
  return fail(error, status_of(st.code()), st.to_string().c_str());
}

// Runs fn, turning an exception that escapes it into CSPZ_INTERNAL with its message: no function
// of the C API throws (cspz.h).
template <typename Fn>
cspz_status guarded(cspz_error* error, Fn&& fn) noexcept {
  try {
    return fn();
  } catch (const std::bad_alloc&) {
    return fail(error, CSPZ_INTERNAL, "internal error: out of memory");
  } catch (const std::exception& e) {
    char m[CSPZ_ERROR_CAPACITY];
    std::snprintf(m, sizeof m, "internal error: %s", e.what());
    return fail(error, CSPZ_INTERNAL, m);
  } catch (...) {
    return fail(error, CSPZ_INTERNAL, "internal error: an unknown exception");
  }
}

std::span<const uint8_t> bytes_of(const void* file, size_t size) { return {static_cast<const uint8_t*>(file), size}; }

}  // namespace

extern "C" {

cspz_status cspz_work_size(const void* file, size_t file_size, size_t cache_bytes, size_t* work_size,
                           cspz_error* error) {
  if (file == nullptr || work_size == nullptr)
    return fail(error, CSPZ_INVALID_ARGUMENT, "file and work_size must not be NULL");
  return guarded(error, [&] {
    auto container = cspz::ContainerReader::open(cspz::MemoryFile::borrowing(bytes_of(file, file_size)));
    if (!container.is_ok()) return report(container.status(), error);
    *work_size = kHeadBytes + cspz::Reader::cache_memory(**container, options_for(cache_bytes)).total();
    return report(cspz::Status::ok(), error);
  });
}

cspz_status cspz_open(const void* file, size_t file_size, size_t cache_bytes, void* work, size_t work_size,
                      cspz_reader** reader, cspz_error* error) {
  if (file == nullptr || work == nullptr || reader == nullptr) {
    return fail(error, CSPZ_INVALID_ARGUMENT, "file, work and reader must not be NULL");
  }
  if (reinterpret_cast<uintptr_t>(work) % kWorkAlignment != 0) {
    return fail(error, CSPZ_INVALID_ARGUMENT, "work memory must be aligned to 64 bytes");
  }
  *reader = nullptr;
  size_t need = 0;
  const cspz_status sized = cspz_work_size(file, file_size, cache_bytes, &need, error);
  if (sized != CSPZ_OK) return sized;
  if (work_size < need) {
    char m[CSPZ_ERROR_CAPACITY];
    std::snprintf(m, sizeof m, "work memory of %zu bytes is smaller than the %zu this file needs", work_size, need);
    return fail(error, CSPZ_WORK_TOO_SMALL, m);
  }
  auto* r = new (work) cspz_reader(static_cast<uint8_t*>(work) + kHeadBytes, work_size - kHeadBytes);
  const cspz_status opened = guarded(error, [&] {
    try {
      auto made = cspz::Reader::open(cspz::MemoryFile::borrowing(bytes_of(file, file_size)), options_for(cache_bytes),
                                     &r->memory);
      if (!made.is_ok()) return report(made.status(), error);
      r->reader = std::move(made).value();
      return report(cspz::Status::ok(), error);
    } catch (const std::bad_alloc&) {
      return fail(error, CSPZ_WORK_TOO_SMALL, "work memory ran out while opening");
    }
  });
  if (opened != CSPZ_OK) {
    r->~cspz_reader();
    return opened;
  }
  *reader = r;
  return CSPZ_OK;
}

void cspz_close(cspz_reader* reader) {
  if (reader != nullptr) reader->~cspz_reader();
}

int cspz_rank(const cspz_reader* reader) { return reader == nullptr ? 0 : reader->reader->grid().rank(); }

cspz_status cspz_value(const cspz_reader* reader, const double* angles_deg, size_t angle_count,
                       cspz_interpolation interpolation, float* value, cspz_error* error) {
  if (reader == nullptr || angles_deg == nullptr || value == nullptr) {
    return fail(error, CSPZ_INVALID_ARGUMENT, "reader, angles and value must not be NULL");
  }
  const int mode = c_enum_value(&interpolation);
  if (mode != CSPZ_NEAREST && mode != CSPZ_LINEAR) {
    return fail(error, CSPZ_INVALID_ARGUMENT, "interpolation must be CSPZ_NEAREST or CSPZ_LINEAR");
  }
  const auto interp = mode == CSPZ_LINEAR ? cspz::Interpolation::kLinear : cspz::Interpolation::kNearest;
  return guarded(error, [&] { return report(reader->reader->value({angles_deg, angle_count}, interp, value), error); });
}

cspz_status cspz_is_free(const cspz_reader* reader, const double* angles_deg, size_t angle_count, int* is_free,
                         cspz_error* error) {
  if (reader == nullptr || angles_deg == nullptr || is_free == nullptr) {
    return fail(error, CSPZ_INVALID_ARGUMENT, "reader, angles and is_free must not be NULL");
  }
  return guarded(error, [&] {
    bool free = false;
    const cspz::Status st = reader->reader->is_free({angles_deg, angle_count}, &free);
    if (st.is_ok()) *is_free = free ? 1 : 0;
    return report(st, error);
  });
}

const char* cspz_status_name(cspz_status status) {
  switch (c_enum_value(&status)) {
    case CSPZ_OK:
      return "ok";
    case CSPZ_INVALID_ARGUMENT:
      return "invalid argument";
    case CSPZ_NOT_FOUND:
      return "not found";
    case CSPZ_CORRUPTION:
      return "corruption";
    case CSPZ_UNSUPPORTED:
      return "unsupported";
    case CSPZ_IO_ERROR:
      return "I/O error";
    case CSPZ_INTERNAL:
      return "internal error";
    case CSPZ_WORK_TOO_SMALL:
      return "work memory too small";
  }
  return "unknown status";
}

}  // extern "C"
