// Encodes blocks on worker threads and hands their payloads on in ascending block order, on the
// thread that submits. At most `capacity` blocks are in flight (queued, encoding, or finished
// but not yet handed on), so memory stays bounded whatever the field's size.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "codec/block_encoder.h"
#include "cspz/fill.h"

namespace cspz::detail {

struct BlockJob {
  int64_t block = 0;
  Coord shape{};
  std::vector<float> values;  // forbidden voxels are filled before encoding
  std::vector<uint8_t> forbidden;
  BlockTarget target;
};

struct BlockOutcome {
  Status status;
  std::vector<uint8_t> bytes;
  BlockErrorStats stats;
};

class BlockPipeline {
 public:
  using Emit = std::function<Status(int64_t block, const BlockOutcome& outcome)>;

  // threads <= 1 encodes on the submitting thread. Each job's forbidden voxels are filled
  // with `fill` before it is encoded (empty: kept, unless one is not finite; CompressOptions).
  BlockPipeline(const QuantizerShape& qs, std::optional<FillMethod> fill, int rank, int threads, Emit emit);
  ~BlockPipeline();
  BlockPipeline(const BlockPipeline&) = delete;
  BlockPipeline& operator=(const BlockPipeline&) = delete;

  // REQUIRES: jobs come with consecutive block numbers starting at the first one submitted.
  // Returns the first error of a block handed on so far (encoding or emit).
  Status submit(BlockJob job);
  // Waits for every submitted block and hands it on.
  Status finish();

 private:
  void work();
  struct Worker {
    BlockEncoder encoder;
    FillScratch fill;
  };
  void encode(Worker& worker, BlockJob& job, BlockOutcome* outcome) const;
  // Hands on finished blocks in order; with `all`, waits until none is in flight.
  Status drain(std::unique_lock<std::mutex>& lock, bool all);

  QuantizerShape qs_;
  std::optional<FillMethod> fill_;
  int rank_;
  Emit emit_;
  size_t capacity_;
  std::vector<std::thread> workers_;
  Worker inline_worker_;

  std::mutex mu_;
  std::condition_variable work_ready_;
  std::condition_variable outcome_ready_;
  std::deque<BlockJob> queue_;
  std::map<int64_t, BlockOutcome> done_;
  size_t in_flight_ = 0;
  int64_t next_emit_ = -1;
  bool stopping_ = false;
  Status first_error_;
};

}  // namespace cspz::detail
