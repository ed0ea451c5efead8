// Differential inverse kinematics: a Cartesian twist to joint velocities by damped least squares
// with adaptive damping, within joint velocity and position limits; an arm of more than six
// joints also moves in the null space of its Jacobian, towards the middle of its joint ranges and
// away from its limits (core/redundancy.hpp, the one IK's secondary task).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "maintbot/control/control_status.hpp"
#include "maintbot/control/limits.hpp"
#include "maintbot/core/redundancy.hpp"

namespace maintbot::control {

struct DifferentialIkParams {
  // Adaptive damping (Nakamura & Hanafusa; Chiaverini): λ² = λ_max² (1 − (σ_min/ε)²) when the
  // smallest singular value σ_min of J is below ε, else 0. With λ > 0 no joint speed exceeds
  // |V| / (2λ), the maximum of σ/(σ² + λ²).
  double singular_value_threshold = 0.04;  // ε (J mixes m/rad and rad/rad: a 4 cm lever)
  double max_damping = 0.04;               // λ_max
  double joint_limit_margin = 0.05;        // rad kept free in front of every position limit
  // The null-space motion of a redundant arm, as a velocity: k_p in 1/s, k_l in rad/s. Zero
  // gains leave a redundant arm at the minimum-norm solution.
  PostureGains null_space{0.5, 0.2};
};

class DifferentialIk {
 public:
  // Throws InputError for invalid limits, a non-positive period or threshold, a negative damping
  // or margin, or a margin that leaves no room between the limits.
  void configure(const DifferentialIkParams& params, const JointLimits& limits, double period);

  // Joint velocities qd with J·qd ≈ V_WT, where J is the 6×n geometric Jacobian of the tool
  // frame T (V_WT = J·q̇: [velocity of T's origin; angular velocity], both in W). With n > 6,
  // qd = qd_0 + J⁺(V_WT − J·qd_0): the task exactly (where undamped) plus the null-space part of
  // the secondary motion qd_0. Each joint stays inside a box from its speed limit and its braking
  // distance to the position limits (minus the margin): the joint that leaves its box the most is
  // held at the box edge and the remaining twist V − J_sat·qd_sat is solved again by the free
  // joints (saturation in the null space, Flacco et al. 2012), until every joint is inside.
  // Returns kLimited when a joint saturated, kStoppedNonFinite (qd = 0) for non-finite inputs.
  [[nodiscard]] ControlStatus update(const JointMatrix& J, const JointVector& q, const Twist& V_WT,
                                     JointVector& qd) noexcept;

  // Damping λ and smallest singular value of the last update.
  [[nodiscard]] double damping() const noexcept { return damping_; }
  [[nodiscard]] double min_singular_value() const noexcept { return min_singular_value_; }
  [[nodiscard]] int saturated_joints() const noexcept { return saturated_; }
  // The secondary motion qd_0 of the last update (zero for six joints or fewer).
  [[nodiscard]] const JointVector& secondary_motion() const noexcept { return secondary_; }

 private:
  using JointGram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  kMaxJoints, kMaxJoints>;

  // Damped least-squares solution of J_free·x = V, Σ σ/(σ² + λ²) v uᵀ V; joints not free have
  // zero columns in J_free and get x = 0. Solved through the normal equations by Cholesky (rows
  // (J Jᵀ + λ²)⁻¹ with at least 6 free joints, columns (Jᵀ J + λ²)⁻¹ Jᵀ with fewer, so the matrix
  // is definite whenever the formula is); the SVD only where Cholesky finds it is not.
  void solve(const JointMatrix& J_free, int free_joints, const Twist& V, double lambda2,
             JointVector& x) noexcept;
  void solve_by_svd(const JointMatrix& J_free, const Twist& V, double lambda2,
                    JointVector& x) noexcept;
  [[nodiscard]] double smallest_singular_value(const JointMatrix& J) noexcept;

  DifferentialIkParams params_;
  JointLimits limits_;
  double period_ = 0.0;
  bool configured_ = false;
  Eigen::JacobiSVD<JointMatrix> svd_;
  Eigen::SelfAdjointEigenSolver<Matrix6> row_eigen_;
  Eigen::SelfAdjointEigenSolver<JointGram> column_eigen_;
  Eigen::LLT<Matrix6> row_llt_;
  Eigen::LLT<JointGram> column_llt_;
  JointVector secondary_;
  double damping_ = 0.0;
  double min_singular_value_ = 0.0;
  int saturated_ = 0;
};

}  // namespace maintbot::control
