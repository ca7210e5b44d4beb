// The thread pool behind sample_space.
//
// Workers claim blocks in ascending order and evaluate each into one of a ring of `window`
// slots (block b uses slot b % window); the calling thread waits for block after block in order
// and hands it to the consumer. A worker claims block b only once block b - window has been
// consumed, so at most `window` blocks exist at a time. Each voxel's value is computed by the
// model alone, so the order of evaluation cannot change the output.
#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "core/thread_count.h"
#include "cspz/sampler.h"

namespace cspz {
namespace {

struct Slot {
  std::vector<float> field;
  std::vector<uint8_t> forbidden;
  bool ready = false;  // Invariant: true from the worker's finish until the consumer is done
  Status status;
};

class SamplingPool {
 public:
  SamplingPool(const RobotModel& model, const Grid& grid, const BlockTiling& tiling, const SampleOptions& options)
      : grid_(grid), tiling_(tiling), options_(options) {
    threads_ = static_cast<int>(std::min<int64_t>(detail::threads_to_use(options.threads), tiling.block_count()));
    window_ = 2 * threads_ + 2;
    slots_.resize(static_cast<size_t>(window_));
    for (Slot& s : slots_) {
      s.field.resize(static_cast<size_t>(tiling.max_block_voxels()));
      s.forbidden.resize(static_cast<size_t>(tiling.max_block_voxels()));
    }
    for (int t = 0; t < threads_; ++t) evaluators_.push_back(model.make_evaluator(options.field));
  }

  Status run(BlockConsumer& consumer) {
    std::vector<std::thread> workers;
    for (int t = 0; t < threads_; ++t) workers.emplace_back([this, t] { work(*evaluators_[static_cast<size_t>(t)]); });
    const Status status = consume_in_order(consumer);
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    slot_freed_.notify_all();
    for (std::thread& w : workers) w.join();
    return status;
  }

 private:
  Slot& slot_of(int64_t block) { return slots_[static_cast<size_t>(block % window_)]; }

  void work(ConfigEvaluator& evaluator) {
    for (;;) {
      int64_t block;
      {
        std::unique_lock<std::mutex> lock(mu_);
        slot_freed_.wait(lock, [&] { return stop_ || next_ >= tiling_.block_count() || next_ < consumed_ + window_; });
        if (stop_ || next_ >= tiling_.block_count()) return;
        block = next_++;
      }
      Slot& slot = slot_of(block);
      const auto n = static_cast<size_t>(tiling_.block_voxels(block));
      Status st = evaluator.evaluate_box(grid_, tiling_.block_box(block), std::span<float>(slot.field.data(), n),
                                         std::span<uint8_t>(slot.forbidden.data(), n));
      {
        std::lock_guard<std::mutex> lock(mu_);
        slot.status = std::move(st);
        slot.ready = true;
      }
      block_ready_.notify_all();
    }
  }

  Status consume_in_order(BlockConsumer& consumer) {
    int64_t done_voxels = 0;
    for (int64_t block = 0; block < tiling_.block_count(); ++block) {
      Slot& slot = slot_of(block);
      {
        std::unique_lock<std::mutex> lock(mu_);
        block_ready_.wait(lock, [&] { return slot.ready; });
      }
      if (!slot.status.is_ok()) return slot.status.with_context("block " + std::to_string(block));
      const IndexBox box = tiling_.block_box(block);
      const auto n = static_cast<size_t>(tiling_.block_voxels(block));
      CSPZ_RETURN_IF_ERROR(consumer.consume(block, box, std::span<const float>(slot.field.data(), n),
                                            std::span<const uint8_t>(slot.forbidden.data(), n)));
      {
        std::lock_guard<std::mutex> lock(mu_);
        slot.ready = false;
        consumed_ = block + 1;
      }
      slot_freed_.notify_all();
      done_voxels += static_cast<int64_t>(n);
      if (options_.progress) options_.progress(done_voxels, grid_.size());
    }
    return Status::ok();
  }

  const Grid& grid_;
  const BlockTiling& tiling_;
  const SampleOptions& options_;
  int threads_ = 1;
  int64_t window_ = 4;
  std::vector<Slot> slots_;
  std::vector<std::unique_ptr<ConfigEvaluator>> evaluators_;

  std::mutex mu_;
  std::condition_variable slot_freed_;   // a slot became free, or stop_
  std::condition_variable block_ready_;  // a slot became ready
  int64_t next_ = 0;                     // the next block to claim
  int64_t consumed_ = 0;                 // blocks handed to the consumer
  bool stop_ = false;
};

}  // namespace

Status sample_space(const RobotModel& model, const Grid& grid, const BlockTiling& tiling, const SampleOptions& options,
                    BlockConsumer& consumer) {
  if (grid.rank() != model.dof()) {
    return Status::invalid_argument("grid has " + std::to_string(grid.rank()) + " axes but the robot has " +
                                    std::to_string(model.dof()) + " joints");
  }
  if (tiling.rank() != grid.rank() || tiling.grid_shape() != grid.shape()) {
    return Status::invalid_argument("block tiling was made for another grid");
  }
  if (options.threads < 0) return Status::invalid_argument("thread count must not be negative");
  SamplingPool pool(model, grid, tiling, options);
  return pool.run(consumer);
}

}  // namespace cspz
