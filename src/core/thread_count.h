// How many worker threads a `threads` option asks for.
#pragma once

#include <algorithm>
#include <thread>

namespace cspz::detail {

// `threads` itself when positive, else one per core (at least one).
inline int threads_to_use(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace cspz::detail
