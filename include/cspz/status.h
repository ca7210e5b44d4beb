// Status and Result: how every fallible cspz function reports failure.
//
// No exception crosses the decode or I/O paths; a function that can fail returns a Status (or
// a Result<T>, which holds either a T or a non-ok Status). A message names what was wrong and
// where: the file, the section, the block number, the byte offset, as far as the function knows.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace cspz {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // the caller's input is wrong: bad option, bad array, bad angle
  kNotFound,         // a named file, dataset, link or joint does not exist
  kCorruption,       // a file's bytes disagree with the format or with their checksum
  kUnsupported,      // well-formed, but beyond what this build handles (future version, mesh)
  kIOError,          // the operating system refused a read or a write
  kInternal,         // a bug in cspz
};

class Status {
 public:
  Status() = default;  // ok
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return {}; }
  static Status invalid_argument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status not_found(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status corruption(std::string m) { return {StatusCode::kCorruption, std::move(m)}; }
  static Status unsupported(std::string m) { return {StatusCode::kUnsupported, std::move(m)}; }
  static Status io_error(std::string m) { return {StatusCode::kIOError, std::move(m)}; }
  static Status internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

  bool is_ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "corruption: field block 12 at byte 4096: checksum mismatch"
  std::string to_string() const;

  // Returns a copy whose message is "<context>: <message>"; ok stays ok.
  Status with_context(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

const char* status_code_name(StatusCode code);

// The command-line exit status for a failure: 2 for bad usage or input (invalid argument, not
// found, corruption, unsupported), 1 for everything else; 0 for ok.
int exit_code_for(const Status& status);

// Result<T>: a T, or the Status that explains why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    assert(!std::get<Status>(v_).is_ok() && "a Result built from a Status needs an error");
  }

  bool is_ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return is_ok(); }

  // REQUIRES: is_ok()
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  // Ok when a value is held.
  Status status() const { return is_ok() ? Status::ok() : std::get<Status>(v_); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace cspz

// Returns from the enclosing function when `expr` (a Status) is not ok.
#define CSPZ_RETURN_IF_ERROR(expr)                  \
  do {                                              \
    ::cspz::Status cspz_status_ = (expr);           \
    if (!cspz_status_.is_ok()) return cspz_status_; \
  } while (0)

#define CSPZ_CONCAT_INNER_(a, b) a##b
#define CSPZ_CONCAT_(a, b) CSPZ_CONCAT_INNER_(a, b)

// Declares `lhs` from a Result, or returns its Status from the enclosing function.
//   CSPZ_ASSIGN_OR_RETURN(auto file, open_file(path));
#define CSPZ_ASSIGN_OR_RETURN(lhs, expr) CSPZ_ASSIGN_OR_RETURN_IMPL_(CSPZ_CONCAT_(cspz_result_, __LINE__), lhs, expr)
#define CSPZ_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                \
  if (!tmp.is_ok()) return tmp.status();            \
  lhs = std::move(tmp).value()
