#include "maintbot/sim/joint_cascade.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

// Counts heap allocations so the test can prove update() of the 1 kHz loop never allocates.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace maintbot::sim {
namespace {

robot::JointLimits limits() {
  return {robot::VectorX::Constant(2, -3.0), robot::VectorX::Constant(2, 3.0),
          robot::VectorX::Constant(2, 2.0), robot::VectorX::Constant(2, 50.0)};
}

// A unit-inertia joint under a constant 5 N m load (like gravity) must settle back on its
// reference: the velocity loop's integral takes the load, so the steady-state error is zero
// (checked to 1e-6 rad after 3 s, many times the position loop's 1 / 16 s time constant).
TEST(JointCascade, RejectsAConstantLoadWithZeroSteadyStateError) {
  JointCascade cascade;
  const robot::VectorX inertia = robot::VectorX::Ones(2);
  cascade.configure(cascade_gains_for_inertia(inertia, 80.0), limits(), 1e-3, 10.0);
  robot::VectorX q = robot::VectorX::Zero(2);
  robot::VectorX qd = robot::VectorX::Zero(2);
  robot::VectorX tau = robot::VectorX::Zero(2);
  const robot::VectorX command = robot::VectorX::Zero(2);
  cascade.reset(q, robot::VectorX::Zero(2));
  const long before = g_allocations.load();
  for (int i = 0; i < 3000; ++i) {
    (void)cascade.update(q, qd, command, tau);
    for (int j = 0; j < 2; ++j) {
      qd[j] += (tau[j] - 5.0) / inertia[j] * 1e-3;  // semi-implicit Euler of I qdd = tau - load
      q[j] += qd[j] * 1e-3;
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_NEAR(q[0], 0.0, 1e-6);
  EXPECT_NEAR(tau[0], 5.0, 1e-3);
}

// Torque saturates at the effort limit and the reference never leaves the position limits.
TEST(JointCascade, ClampsTorqueAndReference) {
  JointCascade cascade;
  cascade.configure(cascade_gains_for_inertia(robot::VectorX::Ones(2), 80.0), limits(), 1e-3, 10.0);
  robot::VectorX q = robot::VectorX::Zero(2);
  robot::VectorX tau = robot::VectorX::Zero(2);
  cascade.reset(q, robot::VectorX::Zero(2));
  for (int i = 0; i < 5000; ++i) {
    (void)cascade.update(q, robot::VectorX::Zero(2), robot::VectorX::Constant(2, 2.0), tau);
  }
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), 50.0);
  EXPECT_DOUBLE_EQ(cascade.position_reference()[0], 3.0);
}

}  // namespace
}  // namespace maintbot::sim
