// The paper experiment on a 3- and 4-joint configuration: every table and figure is written, the
// CSV columns are the documented ones, and the values agree with recomputations from the raw
// arrays made here (a direct histogram, the path cost summed by hand).
#include <gtest/gtest.h>
#include <unistd.h>

#include <zfp.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../robot/test_scale.h"
#include "cspz/compressor.h"
#include "cspz/reader.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "csv_file.h"
#include "experiments/compressed_map.h"
#include "experiments/paper_experiment.h"

namespace cspz::experiments {
namespace {

using testing::CsvFile;
using testing::read_csv_file;

InchwormParams inchworm_params(int joints) {
  InchwormParams p;
  p.links = joints;
  return p;
}

// The default inchworm sampled here, independently of the runner's own setup.
SampledSpace sample_inchworm(int joints, int64_t samples) {
  auto model = make_inchworm(inchworm_params(joints), Scene::default_scene()).value();
  const Grid grid = Grid::make(model->default_axes(samples)).value();
  return sample_in_memory(*model, grid, SampleOptions{}).value();
}

double d(const std::map<std::string, std::string>& row, const std::string& key) { return std::stod(row.at(key)); }

class PaperRunner : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process: each needs its own folder.
    dir_ = new std::string(::testing::TempDir() + "/cspz_paper_runner_" + std::to_string(::getpid()));
    std::filesystem::remove_all(*dir_);
    PaperOptions o;
    o.out_dir = *dir_;
    o.table_joints = {3, 4};
    o.samples_per_joint = test::small_scale() ? 10 : 19;
    // The 4-joint table rows stream (analytic mask), the 3-joint ones do not.
    o.stream_above_voxels = o.samples_per_joint * o.samples_per_joint * o.samples_per_joint;
    o.zfp_joints = {3};
    o.entropy_joints = 4;
    o.entropy_steps_deg = test::small_scale() ? std::vector<double>{30, 36} : std::vector<double>{15, 20, 30, 36};
    o.roadmap_joints = 4;
    o.anchors = test::small_scale() ? 6 : 15;
    o.roadmap_seeds = {1, 2};
    options_ = new PaperOptions(o);
    status_ = new Status(run_paper_experiment(o, [](const std::string&) {}));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete options_;
    delete status_;
  }
  static std::string file(const std::string& name) { return *dir_ + "/" + name; }

  static std::string* dir_;
  static PaperOptions* options_;
  static Status* status_;
};
std::string* PaperRunner::dir_ = nullptr;
PaperOptions* PaperRunner::options_ = nullptr;
Status* PaperRunner::status_ = nullptr;

TEST_F(PaperRunner, WritesEveryFileWithItsColumns) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const std::map<std::string, std::vector<std::string>> columns = {
      {"compression.csv",
       {"joints", "voxels", "free_voxels", "rate_mode", "rate_value", "file_bytes", "field_bytes", "mask_bytes",
        "ratio_vs_float32", "ratio_vs_8bit", "normalised_mse", "normalised_max_error", "field_codec", "mask_codec",
        "seconds"}},
      {"zfp.csv",
       {"joints", "voxels", "max_error", "zfp_bytes", "zfp_tolerance", "zfp_max_error", "zfp_tries",
        "zfp_compress_seconds", "zfp_decompress_seconds"}},
      {"entropy.csv",
       {"step_deg", "samples", "voxels", "free_voxels", "value_entropy_bits", "difference_entropy_bits",
        "differences"}},
      {"slice_levels.csv", {"level", "rate", "bytes", "normalised_mse", "normalised_max_error"}},
      {"slices.csv", {"level", "joint1_deg", "joint2_deg", "joint3_deg", "value", "free"}},
      {"roadmap.csv",
       {"seed", "anchors", "found_raw", "found_restored", "same_vertices", "identical", "cost_raw", "cost_restored",
        "cost_relative_difference", "summed_abs_field_raw", "summed_abs_field_restored", "summed_abs_field_difference",
        "cost_restored_path_on_raw"}},
      {"roadmap_path.csv",
       {"label", "index", "vertex", "q1", "q2", "q3", "q4", "x0", "y0", "x1", "y1", "x2", "y2", "x3", "y3", "x4",
        "y4"}},
  };
  for (const auto& [name, cols] : columns) {
    const CsvFile f = read_csv_file(file(name));
    EXPECT_EQ(f.columns, cols) << name;
    EXPECT_FALSE(f.rows.empty()) << name;
  }
  for (const char* png : {"tables.png", "mse_vs_joints.png", "entropy.png", "slices.png", "roadmap.png"})
    EXPECT_TRUE(testing::is_png(file(png))) << png;
  EXPECT_TRUE(std::filesystem::exists(file("report.md")));
  const auto sections = nlohmann::json::parse(std::ifstream(file("sections.json")))["sections"];
  for (const char* s : {"tables", "entropy", "slices", "roadmap", "zfp"}) EXPECT_TRUE(sections.contains(s)) << s;
}

// The normalised MSE and maximum error of every table row, recomputed here from the raw arrays
// and a full decode of the same file through the reader.
TEST_F(PaperRunner, TablesMatchAFullDecompress) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const CsvFile f = read_csv_file(file("compression.csv"));
  const size_t rates = options_->thresholds.size() + options_->max_errors.size();
  ASSERT_EQ(f.rows.size(), options_->table_joints.size() * rates);
  for (const int joints : options_->table_joints) {
    const SampledSpace raw = sample_inchworm(joints, options_->samples_per_joint);
    for (const auto& row : f.rows) {
      if (std::stoi(row.at("joints")) != joints) continue;
      const bool threshold = row.at("rate_mode") == "threshold";
      ASSERT_TRUE(threshold || row.at("rate_mode") == "max-error");
      const RateControl rate{threshold ? RateMode::kThreshold : RateMode::kMaxError, d(row, "rate_value")};
      const bool streamed = raw.grid.size() > options_->stream_above_voxels;
      EXPECT_EQ(row.at("mask_codec"), streamed ? "mask-analytic" : "mask-lossless");
      // Streamed spaces and the threshold rows are the DCT's; the others, whichever codec alone
      // gives the smaller field (tt on a tie).
      if (streamed || threshold) {
        EXPECT_EQ(row.at("field_codec"), "dct");
      } else {
        CompressOptions alone;
        alone.fill.reset();
        alone.rate = rate;
        alone.codec = FieldCodec::kTt;
        CountingBlockSink tt, dct;
        const int64_t tt_bytes = compress_field(raw, alone, tt).value().stats.payload_bytes;
        alone.codec = FieldCodec::kDct;
        const int64_t dct_bytes = compress_field(raw, alone, dct).value().stats.payload_bytes;
        EXPECT_EQ(row.at("field_codec"), tt_bytes <= dct_bytes ? "tt" : "dct");
        EXPECT_EQ(std::stoll(row.at("field_bytes")), std::min(tt_bytes, dct_bytes));
      }
      const CompressedMap map =
          streamed
              ? stream_to_memory(*make_inchworm(inchworm_params(joints), Scene::default_scene()).value(), raw.grid,
                                 rate, 1)
                    .value()
              : compress_to_memory(raw, encode_experiment_mask(raw).value(), rate, FieldLayout::kWholeAxes, 1).value();
      if (streamed) {
        EXPECT_EQ(std::stoll(row.at("mask_bytes")), 0);
      }
      EXPECT_EQ(std::stoll(row.at("file_bytes")), static_cast<int64_t>(map.file.size())) << "same bytes, any threads";
      const auto reader = Reader::open_memory(map.file).value();
      std::vector<float> field(static_cast<size_t>(raw.grid.size()));
      std::vector<uint8_t> forbidden(field.size());
      ASSERT_TRUE(reader->read_box(raw.grid.whole(), field, forbidden).is_ok());
      EXPECT_EQ(forbidden, raw.forbidden);
      double scale = 0, sum = 0, worst = 0, n = 0;
      for (size_t i = 0; i < field.size(); ++i)
        if (!raw.forbidden[i]) scale = std::max(scale, std::abs(double(raw.field[i])));
      for (size_t i = 0; i < field.size(); ++i) {
        if (raw.forbidden[i]) continue;
        const double e = double(field[i]) - double(raw.field[i]);
        sum += e * e;
        worst = std::max(worst, std::abs(e));
        n += 1;
      }
      EXPECT_NEAR(d(row, "normalised_mse"), sum / n / (scale * scale), 1e-9 * sum / n / (scale * scale) + 1e-300);
      EXPECT_NEAR(d(row, "normalised_max_error"), worst / scale, 1e-9 * worst / scale + 1e-300);
      if (!threshold) {
        EXPECT_LE(worst / scale, rate.value) << "--max-error is a guarantee";
      }
      const double voxels = double(raw.grid.size());
      EXPECT_NEAR(d(row, "ratio_vs_float32"), 4 * voxels / map.file.size(), 1e-8 * voxels);
      EXPECT_NEAR(d(row, "ratio_vs_8bit"), voxels / map.file.size(), 1e-8 * voxels);
    }
  }
}

// zfp's rows: its bytes and error recomputed here by running zfp at the reported tolerance on the
// raw array, the bound met, and twice the tolerance failing it (the search keeps the largest).
TEST_F(PaperRunner, ZfpRowsAreZfpRunsThatMeetTheBound) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const CsvFile f = read_csv_file(file("zfp.csv"));
  ASSERT_EQ(f.rows.size(), options_->max_errors.size());
  const SampledSpace raw = sample_inchworm(3, options_->samples_per_joint);
  const double scale = raw.max_abs_free();
  const auto n = static_cast<size_t>(options_->samples_per_joint);
  // zfp at tolerance tol on the 3-joint array: {bytes, max error over free voxels / scale}.
  auto run_zfp = [&](double tol) {
    std::vector<float> in = raw.field, out(in.size());
    zfp_field* fin = zfp_field_3d(in.data(), zfp_type_float, n, n, n);
    zfp_field* fout = zfp_field_3d(out.data(), zfp_type_float, n, n, n);
    zfp_stream* zs = zfp_stream_open(nullptr);
    zfp_stream_set_accuracy(zs, tol);
    std::vector<unsigned char> buf(zfp_stream_maximum_size(zs, fin));
    bitstream* bs = stream_open(buf.data(), buf.size());
    zfp_stream_set_bit_stream(zs, bs);
    const size_t bytes = zfp_compress(zs, fin);
    zfp_stream_rewind(zs);
    EXPECT_NE(zfp_decompress(zs, fout), 0u);
    double worst = 0;
    for (size_t i = 0; i < in.size(); ++i)
      if (!raw.forbidden[i]) worst = std::max(worst, std::abs(double(out[i]) - double(raw.field[i])));
    zfp_field_free(fin);
    zfp_field_free(fout);
    zfp_stream_close(zs);
    stream_close(bs);
    return std::pair<int64_t, double>{static_cast<int64_t>(bytes), worst / scale};
  };
  for (const auto& row : f.rows) {
    const double e = d(row, "max_error");
    EXPECT_LE(d(row, "zfp_max_error"), e);
    const auto [bytes, err] = run_zfp(d(row, "zfp_tolerance"));
    EXPECT_EQ(std::stoll(row.at("zfp_bytes")), bytes);
    EXPECT_NEAR(d(row, "zfp_max_error"), err, 1e-6 * err);
    if (d(row, "zfp_tolerance") >= e * scale && std::stoi(row.at("zfp_tries")) < 40) {
      EXPECT_GT(run_zfp(2 * d(row, "zfp_tolerance")).second, e) << "a larger tolerance meets the bound too";
    }
  }
}

TEST_F(PaperRunner, EntropyMatchesADirectHistogram) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const CsvFile f = read_csv_file(file("entropy.csv"));
  ASSERT_EQ(f.rows.size(), options_->entropy_steps_deg.size());
  for (const auto& row : f.rows) {
    const double step = d(row, "step_deg");
    const auto samples = static_cast<int64_t>(std::lround(180.0 / step)) + 1;
    EXPECT_EQ(std::stoll(row.at("samples")), samples);
    const SampledSpace s = sample_inchworm(4, samples);
    double scale = 0;
    for (size_t i = 0; i < s.field.size(); ++i)
      if (!s.forbidden[i]) scale = std::max(scale, std::abs(double(s.field[i])));
    std::map<long, double> hist;
    double n = 0;
    for (size_t i = 0; i < s.field.size(); ++i) {
      if (s.forbidden[i]) continue;
      hist[std::lround(127.0 * s.field[i] / scale)] += 1;
      n += 1;
    }
    double h = 0;
    for (const auto& [k, c] : hist) h -= c / n * std::log2(c / n);
    EXPECT_EQ(std::stoll(row.at("free_voxels")), static_cast<int64_t>(n));
    EXPECT_NEAR(d(row, "value_entropy_bits"), h, 1e-8) << "step " << step;
  }
  // The finest step's neighbour differences carry less information than the coarsest's.
  EXPECT_LT(d(f.rows.front(), "difference_entropy_bits"), d(f.rows.back(), "difference_entropy_bits"));
}

TEST_F(PaperRunner, SlicesHoldTheRawValues) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const SampledSpace raw = sample_inchworm(3, options_->samples_per_joint);
  const CsvFile f = read_csv_file(file("slices.csv"));
  const int64_t n = options_->samples_per_joint;
  EXPECT_EQ(static_cast<int64_t>(f.rows.size()),
            static_cast<int64_t>(options_->slice_joint1_deg.size() * (options_->slice_thresholds.size() + 1)) * n * n);
  for (const auto& row : f.rows) {
    if (row.at("level") != "raw") continue;
    const Coord v{raw.grid.axis(0).nearest_index(d(row, "joint1_deg")),
                  raw.grid.axis(1).nearest_index(d(row, "joint2_deg")),
                  raw.grid.axis(2).nearest_index(d(row, "joint3_deg"))};
    const auto flat = static_cast<size_t>(raw.grid.flat_index(v));
    EXPECT_NEAR(d(row, "value"), raw.field[flat], 1e-6);
    EXPECT_EQ(row.at("free"), raw.forbidden[flat] ? "0" : "1");
  }
  const CsvFile levels = read_csv_file(file("slice_levels.csv"));
  ASSERT_EQ(levels.rows.size(), options_->slice_thresholds.size() + 1);
  EXPECT_EQ(std::stoll(levels.rows[0].at("bytes")), 4 * raw.grid.size());
  EXPECT_EQ(d(levels.rows[0], "normalised_mse"), 0.0);
}

TEST_F(PaperRunner, RoadmapPathIsFreeConnectedAndCostsWhatItSays) {
  ASSERT_TRUE(status_->is_ok()) << status_->message();
  const SampledSpace raw = sample_inchworm(4, options_->samples_per_joint);
  const Grid& g = raw.grid;
  const CsvFile table = read_csv_file(file("roadmap.csv"));
  ASSERT_EQ(table.rows.size(), 2u);
  ASSERT_EQ(table.rows[0].at("found_raw"), "1");
  ASSERT_EQ(table.rows[0].at("found_restored"), "1");
  const CsvFile poses = read_csv_file(file("roadmap_path.csv"));
  std::vector<Coord> path;
  InchwormParams params;
  params.links = 4;
  for (const auto& row : poses.rows) {
    if (row.at("label") != "raw") continue;
    std::vector<double> q;
    Coord v{};
    for (int k = 0; k < 4; ++k) {
      q.push_back(d(row, "q" + std::to_string(k + 1)));
      v[k] = g.axis(k).nearest_index(q.back());
    }
    EXPECT_EQ(raw.forbidden[static_cast<size_t>(g.flat_index(v))], 0);
    const auto joints = inchworm_joint_positions(params, q);
    EXPECT_NEAR(d(row, "x4"), joints[4].x, 1e-8);
    EXPECT_NEAR(d(row, "y4"), joints[4].y, 1e-8);
    path.push_back(v);
  }
  ASSERT_GE(path.size(), 2u);
  const auto task = nlohmann::json::parse(std::ifstream(file("roadmap_task.json")));
  const auto start = task["start_deg"].get<std::vector<double>>();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(path.front()[k], g.axis(k).nearest_index(start[k]));
  // The trapezoidal integral of |tau| along the path, in radians (planner.h), summed by hand.
  const double step = g.axis(0).step_deg() * M_PI / 180.0;
  double cost = 0, summed = std::abs(double(raw.field[static_cast<size_t>(g.flat_index(path[0]))]));
  for (size_t i = 1; i < path.size(); ++i) {
    int changed = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LE(std::abs(path[i][k] - path[i - 1][k]), 1);
      changed += path[i][k] != path[i - 1][k];
    }
    const double a = std::abs(double(raw.field[static_cast<size_t>(g.flat_index(path[i - 1]))]));
    const double b = std::abs(double(raw.field[static_cast<size_t>(g.flat_index(path[i]))]));
    cost += std::sqrt(double(changed)) * step * (a + b) / 2;
    summed += b;
  }
  EXPECT_NEAR(d(table.rows[0], "cost_raw"), cost, 1e-8 * cost);
  EXPECT_NEAR(d(table.rows[0], "summed_abs_field_raw"), summed, 1e-8 * summed);
}

// --only: the sections left out are marked skipped, and the report ignores a CSV file an earlier
// run left in the folder.
TEST(PaperRunnerOnly, RunsTheSectionsAskedForAndIgnoresStaleFiles) {
  const std::string dir = ::testing::TempDir() + "/cspz_paper_only_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/compression.csv") << "joints,rate_mode\n3,stale-row-marker\n";
  PaperOptions o = PaperOptions::paper(/*quick=*/true);
  o.out_dir = dir;
  o.only = {"entropy"};
  o.entropy_steps_deg = {30, 36};
  ASSERT_TRUE(run_paper_experiment(o, [](const std::string&) {}).is_ok());
  const auto sections = nlohmann::json::parse(std::ifstream(dir + "/sections.json"))["sections"];
  EXPECT_EQ(sections["entropy"]["status"], "done");
  for (const char* s : {"tables", "slices", "roadmap", "zfp"}) EXPECT_EQ(sections[s]["status"], "skipped") << s;
  EXPECT_EQ(read_csv_file(dir + "/entropy.csv").rows.size(), 2u);
  std::stringstream report;
  report << std::ifstream(dir + "/report.md").rdbuf();
  EXPECT_NE(report.str().find("Tables 1 and 2 and Figure 6: not produced in this run (not asked for (--only))"),
            std::string::npos)
      << report.str();
  EXPECT_EQ(report.str().find("stale-row-marker"), std::string::npos) << "the stale row must not be shown";
  std::filesystem::remove_all(dir);

  o.only = {"tabels"};
  const Status bad = run_paper_experiment(o, [](const std::string&) {});
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("tabels"), std::string::npos);
}

}  // namespace
}  // namespace cspz::experiments
