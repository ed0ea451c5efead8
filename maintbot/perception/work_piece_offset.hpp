// The work piece's offset from its prior, from every component found in place on it. The parts
// of a machine standing where its model says share one offset: the machine's own (within the
// scenario's uncertainty). One component's fit can pin a direction of it weakly (a block seen on
// its top and long sides, its ends edge-on or not at all), where the parts on it pin that
// direction well. The joint estimate is a linearized fit of the shapes together at their prior
// relative poses: each fit's offset counts by its information (ShapeFit::information).
#pragma once

#include <span>

#include "maintbot/core/pose.hpp"

namespace maintbot::perception {

// One component's estimate of the work piece's offset from its prior, with its fit's
// information (about W's origin).
struct OffsetEstimate {
  Pose X_correction = Pose::Identity();  // registered pose times the prior's inverse
  Matrix6 information = Matrix6::Zero();
};

// The rigid motion [t; w] about c: p' = c + R(w)(p - c) + t (w a rotation vector). The ICP's
// steps and the fused offset are both in this form.
[[nodiscard]] Pose motion_about(const Vector6& x, const Vector3& c);

// The offset the estimates share, as a correction applied in W (X_WC = X_correction X_WC_prior):
// from `own` (the base's fit), moved by the information-weighted mean of the other estimates'
// differences from it (the [t; w] about c minimizing sum_k (x - x_k)^T A_k (x - x_k)), in the
// directions they pin. A direction nothing pins stays at `own`; an estimate away from `own` in a
// direction `own` pins well by itself is a part that moved on its own and is left out.
[[nodiscard]] Pose fuse_offsets(const OffsetEstimate& own, std::span<const OffsetEstimate> others,
                                const Vector3& c);

}  // namespace maintbot::perception
