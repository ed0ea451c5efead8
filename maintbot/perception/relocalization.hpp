// Re-localization of one component (issue 17): after a failure that leaves the belief about it
// wrong (the markers lost in a servo, a part dropped), the executor takes new views and this
// finds the component in them with the survey's ICP and fit test (perception::Localizer), from a
// few starts: where it was believed, and, for a part that may have fallen, where the points near
// it that no known surface explains lie, the part standing or lying on the table there.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/localization.hpp"

namespace maintbot::perception {

struct RelocalizationQuery {
  std::size_t component = 0;  // index into the prior, copied into the observation
  std::string name;
  model::Shape shape;
  Pose X_WC_belief = Pose::Identity();  // the first start, and what "displaced" is measured from
  // The other components where the run believes them (and the held part where the gripper
  // holds it): their surfaces explain the points on them, withheld from the fit.
  std::vector<PlacedShape> known;
  // m: > 0 also searches the unexplained points above the table within this horizontal distance
  // of the belief (a dropped part); 0: the belief is the only start.
  double search_radius = 0.0;
  double table_z = 0.0;  // the table top (points within explained_distance of it are the table's)
};

// The component's pose in `scene`: the start whose fit explains the largest fraction of its
// expected surface wins. Status as in Localizer::localize: unobserved when no start expects
// min_expected samples, absent below absent_below, displaced beyond the displacement thresholds
// from the belief.
[[nodiscard]] Observation relocalize(const Localizer& localizer, const RelocalizationQuery& query,
                                     const Scene& scene);

// The starts relocalize() tries (exposed for tests): the belief first, then per cluster of
// unexplained points within the search radius the part resting on the table at the cluster,
// upright and, for a cylinder, lying along the cluster's long horizontal direction.
[[nodiscard]] std::vector<Pose> relocalization_starts(const Localizer& localizer,
                                                      const RelocalizationQuery& query,
                                                      const Scene& scene);

}  // namespace maintbot::perception
