#include "codec/block_pipeline.h"

#include <cmath>

namespace cspz::detail {

BlockPipeline::BlockPipeline(const QuantizerShape& qs, std::optional<FillMethod> fill, int rank, int threads, Emit emit)
    : qs_(qs),
      fill_(fill),
      rank_(rank),
      emit_(std::move(emit)),
      capacity_(threads <= 1 ? 1 : 2 * static_cast<size_t>(threads)) {
  if (threads > 1) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
}

BlockPipeline::~BlockPipeline() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& t : workers_) t.join();
}

void BlockPipeline::encode(Worker& worker, BlockJob& job, BlockOutcome* outcome) const {
  bool fill = fill_.has_value();
  for (size_t i = 0; !fill && i < job.values.size(); ++i) fill = job.forbidden[i] && !std::isfinite(job.values[i]);
  if (fill) {
    fill_forbidden(fill_.value_or(FillMethod::kBiharmonic), rank_, job.shape, job.values, job.forbidden, &worker.fill);
  }
  outcome->status = worker.encoder.encode(qs_, rank_, job.shape, job.values, job.forbidden, job.target, &outcome->bytes,
                                          &outcome->stats);
  if (!outcome->status.is_ok())
    outcome->status = outcome->status.with_context("field block " + std::to_string(job.block));
}

void BlockPipeline::work() {
  Worker worker;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;
    BlockJob job = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    const int64_t block = job.block;
    BlockOutcome outcome;
    encode(worker, job, &outcome);
    job = BlockJob{};  // frees the block's arrays before its outcome waits for its turn
    lock.lock();
    done_.emplace(block, std::move(outcome));
    outcome_ready_.notify_all();
  }
}

Status BlockPipeline::drain(std::unique_lock<std::mutex>& lock, bool all) {
  for (;;) {
    auto it = done_.find(next_emit_);
    if (it != done_.end()) {
      BlockOutcome outcome = std::move(it->second);
      done_.erase(it);
      --in_flight_;
      const int64_t block = next_emit_++;
      lock.unlock();
      Status s = outcome.status.is_ok() ? emit_(block, outcome) : outcome.status;
      lock.lock();
      if (!s.is_ok() && first_error_.is_ok()) first_error_ = s;
      continue;
    }
    if (in_flight_ < capacity_ && !all) return first_error_;
    if (in_flight_ == 0) return first_error_;
    outcome_ready_.wait(lock);
  }
}

Status BlockPipeline::submit(BlockJob job) {
  std::unique_lock<std::mutex> lock(mu_);
  if (next_emit_ < 0) next_emit_ = job.block;
  if (!first_error_.is_ok()) return first_error_;
  if (workers_.empty()) {
    BlockOutcome outcome;
    lock.unlock();
    encode(inline_worker_, job, &outcome);
    Status s = outcome.status.is_ok() ? emit_(job.block, outcome) : outcome.status;
    lock.lock();
    ++next_emit_;
    if (!s.is_ok()) first_error_ = s;
    return first_error_;
  }
  ++in_flight_;
  queue_.push_back(std::move(job));
  work_ready_.notify_one();
  return drain(lock, false);
}

Status BlockPipeline::finish() {
  std::unique_lock<std::mutex> lock(mu_);
  return drain(lock, true);
}

}  // namespace cspz::detail
