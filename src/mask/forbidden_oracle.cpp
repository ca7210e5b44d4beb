#include "cspz/forbidden_oracle.h"

#include <atomic>

namespace cspz {

namespace {
std::atomic<ForbiddenOracleFactory> installed_factory{nullptr};
}  // namespace

void set_forbidden_oracle_factory(ForbiddenOracleFactory factory) { installed_factory.store(factory); }

ForbiddenOracleFactory forbidden_oracle_factory() { return installed_factory.load(); }

}  // namespace cspz
