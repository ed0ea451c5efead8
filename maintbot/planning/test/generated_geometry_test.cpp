// The generator's assemblies touch where their contacts say (model/geometry_check.hpp), as every
// shipped model must, so a generated scenario written out would validate without --lenient.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "maintbot/model/geometry_check.hpp"
#include "maintbot/planning/generator.hpp"

namespace maintbot::planning {
namespace {

TEST(GeneratedGeometry, EveryKindAndSeedPassesTheGeometricChecks) {
  for (const GeneratedKind kind : {GeneratedKind::kStacks, GeneratedKind::kScrewedGrid,
                                   GeneratedKind::kTree, GeneratedKind::kMixed}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const model::Assembly a = generate_assembly({kind, 40, seed});
      const std::vector<model::GeometryIssue> issues = model::check_geometry(a);
      EXPECT_TRUE(issues.empty()) << "kind " << static_cast<int>(kind) << " seed " << seed
                                  << ": " << issues.size() << " issues, the first: "
                                  << (issues.empty() ? "" : issues.front().message);
    }
  }
}

}  // namespace
}  // namespace maintbot::planning
