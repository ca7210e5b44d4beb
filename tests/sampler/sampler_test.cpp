#include "cspz/sampler.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numeric>
#include <vector>

#include "../robot/default_inchworm.h"
#include "../robot/test_scale.h"
#include "cspz/robot.h"

namespace cspz {
namespace {

SampledSpace sample(const RobotModel& model, const Grid& grid, const BlockTiling& tiling, int threads,
                    FieldKind kind = FieldKind::kTau1) {
  struct Collect final : BlockConsumer {
    SampledSpace* s;
    int64_t expected_block = 0;
    Status consume(int64_t block, const IndexBox& box, std::span<const float> f, std::span<const uint8_t> m) override {
      EXPECT_EQ(block, expected_block++);  // ascending, each block once
      copy_box_in(s->grid, box, f.data(), s->field.data());
      copy_box_in(s->grid, box, m.data(), s->forbidden.data());
      return Status::ok();
    }
  };
  SampledSpace s;
  s.grid = grid;
  s.field.assign(static_cast<size_t>(grid.size()), NAN);
  s.forbidden.assign(static_cast<size_t>(grid.size()), 7);
  Collect c;
  c.s = &s;
  SampleOptions o;
  o.threads = threads;
  o.field = kind;
  EXPECT_TRUE(sample_space(model, grid, tiling, o, c).is_ok());
  EXPECT_EQ(c.expected_block, tiling.block_count());
  return s;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Sampler, OutputIndependentOfThreadsAndTiling) {
  const auto model = testing::default_inchworm(5);
  const Grid grid = Grid::make(model->default_axes(9)).value();
  const SampledSpace one = sample(*model, grid, sampling_tiling(grid, 500), 1, FieldKind::kEffort);
  const int64_t edge3[] = {3};
  const BlockTiling cubes = BlockTiling::make(grid, edge3).value();
  for (int threads : {2, 3}) {
    for (const BlockTiling& t : {sampling_tiling(grid, 500), cubes}) {
      const SampledSpace other = sample(*model, grid, t, threads, FieldKind::kEffort);
      EXPECT_TRUE(same_bits(one.field, other.field)) << threads << " threads";
      EXPECT_EQ(one.forbidden, other.forbidden) << threads << " threads";
    }
  }
  EXPECT_TRUE(one.validate().is_ok());
}

// KDL caches a joint's last pose inside the chain, so URDF evaluators that shared one chain
// leaked poses between threads: this compares threaded sampling with one evaluator alone.
TEST(Sampler, UrdfOutputIndependentOfThreads) {
  const auto model = testing::urdf_inchworm(4);
  const Grid grid = Grid::make(model->default_axes(19)).value();
  const int64_t edge4[] = {4};
  const BlockTiling cubes = BlockTiling::make(grid, edge4).value();
  const SampledSpace one = sample(*model, grid, cubes, 1, FieldKind::kEffort);
  EXPECT_GT(one.forbidden_fraction(), 0.1);
  // A race shows only when threads overlap in time, so several runs (a loaded machine may
  // interleave rather than overlap them).
  for (int run = 0; run < test::scaled(3, 1); ++run) {
    for (int threads : {2, 3, 4}) {
      const SampledSpace other = sample(*model, grid, cubes, threads, FieldKind::kEffort);
      EXPECT_TRUE(same_bits(one.field, other.field)) << threads << " threads";
      EXPECT_EQ(one.forbidden, other.forbidden) << threads << " threads";
    }
  }
}

TEST(Sampler, EveryVoxelAsTheModelEvaluatesItAlone) {
  const auto model = testing::default_inchworm(4);
  const Grid grid = Grid::make(model->default_axes(11)).value();
  SampleOptions o;
  o.threads = 2;
  o.field = FieldKind::kMaxTorque;
  const auto space = sample_in_memory(*model, grid, o);
  ASSERT_TRUE(space.is_ok()) << space.status().to_string();
  EXPECT_EQ(space->info.name, "max-torque");
  EXPECT_EQ(robot_from_json(space->robot_json).value()->to_json(), model->to_json());
  std::vector<double> q(4);
  int64_t forbidden = 0;
  for (int64_t i = 0; i < grid.size(); ++i) {
    grid.angles_of(grid.voxel_of(i), q);
    double v = 0;
    bool f = false;
    ASSERT_TRUE(model->evaluate(q, FieldKind::kMaxTorque, &v, &f).is_ok());
    ASSERT_EQ(space->field[i], static_cast<float>(v)) << i;
    ASSERT_EQ(space->forbidden[i], f ? 1 : 0) << i;
    forbidden += f;
  }
  EXPECT_GT(forbidden, 0);
  EXPECT_NEAR(space->forbidden_fraction(), static_cast<double>(forbidden) / grid.size(), 1e-15);
}

TEST(Sampler, BlocksInFlightStayBounded) {
  // A model wrapper counting evaluated blocks; the consumer sees how many are waiting.
  struct Counting final : RobotModel {
    const RobotModel& inner;
    mutable std::atomic<int64_t> evaluated{0};
    explicit Counting(const RobotModel& m) : inner(m) {}
    int dof() const override { return inner.dof(); }
    std::vector<Axis> default_axes(int64_t s) const override { return inner.default_axes(s); }
    std::string to_json() const override { return inner.to_json(); }
    const Scene& scene() const override { return inner.scene(); }
    std::unique_ptr<ConfigEvaluator> make_evaluator(FieldKind k) const override {
      struct E final : ConfigEvaluator {
        std::unique_ptr<ConfigEvaluator> in;
        std::atomic<int64_t>* count;
        Status evaluate(std::span<const double> q, double* v, bool* f) override { return in->evaluate(q, v, f); }
        Status evaluate_box(const Grid& g, const IndexBox& b, std::span<float> f, std::span<uint8_t> m) override {
          Status s = in->evaluate_box(g, b, f, m);
          ++*count;
          return s;
        }
        void bind_grid(const Grid& g) override { in->bind_grid(g); }
        bool forbidden_voxel(const Coord& v) override { return in->forbidden_voxel(v); }
      };
      auto e = std::make_unique<E>();
      e->in = inner.make_evaluator(k);
      e->count = &evaluated;
      return e;
    }
  };
  const auto base = testing::default_inchworm(4);
  Counting model(*base);
  const Grid grid = Grid::make(model.default_axes(13)).value();
  struct Slow final : BlockConsumer {
    const Counting* m;
    int64_t consumed = 0, worst = 0;
    Status consume(int64_t, const IndexBox&, std::span<const float>, std::span<const uint8_t>) override {
      worst = std::max(worst, m->evaluated.load() - consumed);
      ++consumed;
      return Status::ok();
    }
  } consumer;
  consumer.m = &model;
  SampleOptions o;
  o.threads = 2;
  const BlockTiling tiling = sampling_tiling(grid, 13);
  ASSERT_GT(tiling.block_count(), 100);
  ASSERT_TRUE(sample_space(model, grid, tiling, o, consumer).is_ok());
  EXPECT_LE(consumer.worst, 2 * o.threads + 2);
  EXPECT_EQ(consumer.consumed, tiling.block_count());
}

TEST(Sampler, ConsumerErrorStopsAndIsReturned) {
  const auto model = testing::default_inchworm(3);
  const Grid grid = Grid::make(model->default_axes(19)).value();
  struct Failing final : BlockConsumer {
    int64_t calls = 0;
    Status consume(int64_t block, const IndexBox&, std::span<const float>, std::span<const uint8_t>) override {
      ++calls;
      return block == 2 ? Status::io_error("disk full") : Status::ok();
    }
  } consumer;
  SampleOptions o;
  o.threads = 2;
  const Status st = sample_space(*model, grid, sampling_tiling(grid, 19), o, consumer);
  EXPECT_EQ(st.code(), StatusCode::kIOError);
  EXPECT_EQ(consumer.calls, 3);
}

TEST(Sampler, ProgressAndMismatchedInputs) {
  const auto model = testing::default_inchworm(3);
  const Grid grid = Grid::make(model->default_axes(5)).value();
  std::vector<int64_t> done;
  SampleOptions o;
  o.progress = [&](int64_t d, int64_t total) {
    EXPECT_EQ(total, grid.size());
    done.push_back(d);
  };
  struct Discard final : BlockConsumer {
    Status consume(int64_t, const IndexBox&, std::span<const float>, std::span<const uint8_t>) override { return {}; }
  } discard;
  ASSERT_TRUE(sample_space(*model, grid, sampling_tiling(grid, 5), o, discard).is_ok());
  ASSERT_FALSE(done.empty());
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(done.back(), grid.size());

  const Grid wrong_rank = Grid::make(testing::default_inchworm(4)->default_axes(5)).value();
  EXPECT_EQ(sample_space(*model, wrong_rank, sampling_tiling(wrong_rank), o, discard).code(),
            StatusCode::kInvalidArgument);
  const Grid other = Grid::make(model->default_axes(6)).value();
  EXPECT_EQ(sample_space(*model, grid, sampling_tiling(other), o, discard).code(), StatusCode::kInvalidArgument);
}

TEST(SamplingTiling, SlabsOverTheLastAxes) {
  const Grid grid = Grid::make(std::vector<Axis>(6, Axis{-90, 90, 19})).value();
  const BlockTiling t = sampling_tiling(grid);
  EXPECT_EQ(t.edge()[5], 19);
  EXPECT_EQ(t.edge()[2], 19);
  EXPECT_EQ(t.edge()[1], 2);  // 2 * 19^4 = 260642 <= 2^18
  EXPECT_EQ(t.edge()[0], 1);
  EXPECT_LE(t.max_block_voxels(), int64_t{1} << 18);
}

}  // namespace
}  // namespace cspz
