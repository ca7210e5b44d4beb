#include "cspz/fill.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "core/name_table.h"
#include "fill/fill_buffers.h"

namespace cspz {

namespace {

constexpr detail::NameTable<FillMethod, 4> kFillNames{{{{FillMethod::kMean, "mean"},
                                                        {FillMethod::kNeighbour, "neighbour"},
                                                        {FillMethod::kHarmonic, "harmonic"},
                                                        {FillMethod::kBiharmonic, "biharmonic"}}}};

}  // namespace

const char* fill_method_name(FillMethod method) { return kFillNames.name(method); }

std::string fill_method_names() { return kFillNames.choices(); }

Result<FillMethod> parse_fill_method(std::string_view name) { return kFillNames.parse(name, "fill method"); }

FillScratch::FillScratch() : buffers_(std::make_unique<Buffers>()) {}
FillScratch::~FillScratch() = default;
FillScratch::FillScratch(FillScratch&&) noexcept = default;
FillScratch& FillScratch::operator=(FillScratch&&) noexcept = default;
int FillScratch::last_iterations() const { return buffers_->last_iterations; }
double FillScratch::last_relative_residual() const { return buffers_->last_relative_residual; }

void fill_forbidden(FillMethod method, int rank, const Coord& shape, std::span<float> values,
                    std::span<const uint8_t> forbidden, FillScratch* scratch) {
  assert(rank >= 1 && rank <= kMaxRank);
  assert(values.size() == forbidden.size());
  assert(values.size() < (size_t{1} << 31));
  if (scratch == nullptr) {
    FillScratch local;
    fill_forbidden(method, rank, shape, values, forbidden, &local);
    return;
  }
  const size_t forbidden_count =
      static_cast<size_t>(std::count_if(forbidden.begin(), forbidden.end(), [](uint8_t f) { return f != 0; }));
  detail::FillBuffers& buffers = scratch->buffers();
  buffers.last_iterations = 0;
  buffers.last_relative_residual = 0.0;
  if (forbidden_count == 0) return;
  if (forbidden_count == values.size()) {
    std::fill(values.begin(), values.end(), 0.0f);
    return;
  }
  buffers.stencil.reset(rank, shape);
  assert(static_cast<size_t>(buffers.stencil.voxels()) == values.size());
  switch (method) {
    case FillMethod::kMean:
      detail::fill_mean(values, forbidden, buffers);
      return;
    case FillMethod::kNeighbour:
      detail::fill_neighbour(values, forbidden, buffers);
      return;
    case FillMethod::kHarmonic:
      detail::fill_harmonic(values, forbidden, buffers);
      return;
    case FillMethod::kBiharmonic:
      detail::fill_biharmonic(values, forbidden, buffers);
      return;
  }
}

}  // namespace cspz
