// Working memory for the block decoder targets: n zeroed bytes, 64-byte aligned (as the
// decoders' scratches and a reader's cache slots are).
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <span>

namespace cspz::fuzz {

class AlignedBytes {
 public:
  explicit AlignedBytes(size_t n) : n_(n), p_(static_cast<uint8_t*>(::operator new (n + 64, std::align_val_t{64}))) {
    std::memset(p_.get(), 0, n + 64);
  }
  std::span<uint8_t> span() const { return {p_.get(), n_}; }

 private:
  struct Free {
    void operator()(uint8_t* p) const { ::operator delete (p, std::align_val_t{64}); }
  };
  size_t n_;
  std::unique_ptr<uint8_t, Free> p_;
};

}  // namespace cspz::fuzz
