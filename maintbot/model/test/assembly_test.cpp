#include "maintbot/model/assembly.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace maintbot::model {
namespace {

Feature plane(const char* name, const Vector3& p_CF, const Vector3& n_C) {
  Feature f;
  f.name = name;
  f.type = FeatureType::kPlane;
  f.p_CF = p_CF;
  f.n_C = n_C;
  return f;
}

// A base with a top plane and a lid lying on it, built in code as generators do.
AssemblyData lid_on_base() {
  AssemblyData d;
  d.name = "lid_on_base";
  Component base;
  base.name = "base";
  base.kind = ComponentKind::kBase;
  base.mass = 1.0;
  base.shape.box_size = Vector3(0.1, 0.1, 0.1);
  base.features.push_back(plane("top", Vector3(0, 0, 0.05), Vector3::UnitZ()));
  Component lid;
  lid.name = "lid";
  lid.mass = 0.1;
  lid.shape.box_size = Vector3(0.1, 0.1, 0.01);
  lid.X_AC.translation() = Vector3(0, 0, 0.055);
  lid.X_WS = Pose::Identity();
  lid.features.push_back(plane("bottom", Vector3(0, 0, -0.005), -Vector3::UnitZ()));
  d.components = {base, lid};
  Contact k;
  k.name = "lid_on_base";
  k.type = ContactType::kPlanar;
  k.component_a = 1;
  k.component_b = 0;
  d.contacts = {k};
  return d;
}

TEST(Assembly, IndexesContactsPerComponent) {
  const Assembly a(lid_on_base());
  ASSERT_EQ(a.contacts_of(0).size(), 1u);
  ASSERT_EQ(a.contacts_of(1).size(), 1u);
  EXPECT_EQ(a.contact(a.contacts_of(1)[0]).other(1), 0u);
  EXPECT_EQ(a.find_component("lid"), std::optional<std::size_t>(1));
  EXPECT_FALSE(a.find_component("nothing").has_value());
}

TEST(Assembly, RejectsDanglingContactIndexNamingTheContact) {
  AssemblyData d = lid_on_base();
  d.contacts[0].component_b = 7;
  try {
    const Assembly a(d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "lid_on_base");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("does not exist"));
  }
}

TEST(Assembly, RejectsSelfContactNonUnitNormalAndMissingStorage) {
  AssemblyData self = lid_on_base();
  self.contacts[0].component_b = 1;
  self.contacts[0].feature_b = 0;
  EXPECT_THROW(Assembly{self}, InputError);

  AssemblyData normal = lid_on_base();
  normal.components[0].features[0].n_C = Vector3(0, 0, 2);
  EXPECT_THROW(Assembly{normal}, InputError);

  AssemblyData storage = lid_on_base();
  storage.components[1].X_WS.reset();
  EXPECT_THROW(Assembly{storage}, InputError);
}

TEST(Assembly, PlanarContactNeedsOppositeNormalsWithinOneDegree) {
  AssemblyData d = lid_on_base();
  // 0.5 degree off anti-parallel is accepted, 2 degrees is not.
  d.components[1].features[0].n_C = Eigen::AngleAxisd(0.5 * M_PI / 180, Vector3::UnitX()) *
                                    -Vector3::UnitZ();
  EXPECT_NO_THROW(Assembly{d});
  d.components[1].features[0].n_C = Eigen::AngleAxisd(2.0 * M_PI / 180, Vector3::UnitX()) *
                                    -Vector3::UnitZ();
  EXPECT_THROW(Assembly{d}, InputError);
}

TEST(ContactAlignment, CongruentPlanesFaceEachOtherAndAxesAreParallelEitherWay) {
  // The one check the loader and perception's fusion share: the cosine of the angle by which
  // the feature directions agree with the relation, against the model's 1 degree.
  const Vector3 up = Vector3::UnitZ();
  const auto tilted = [](double deg) {
    const double a = deg * std::numbers::pi / 180.0;
    return Vector3(std::sin(a), 0.0, std::cos(a));
  };
  EXPECT_DOUBLE_EQ(contact_alignment(ContactType::kPlanar, up, -up), 1.0);
  EXPECT_DOUBLE_EQ(contact_alignment(ContactType::kPlanar, up, up), -1.0);  // same side: apart
  EXPECT_NEAR(contact_alignment(ContactType::kScrewed, up, -tilted(30.0)), std::sqrt(3.0) / 2.0,
              1e-12);
  EXPECT_TRUE(contact_aligned(ContactType::kConcentric, up, -up));  // an axis has no sign
  EXPECT_TRUE(contact_aligned(ContactType::kPlanar, up, -tilted(0.9)));
  EXPECT_FALSE(contact_aligned(ContactType::kPlanar, up, -tilted(1.1)));
  EXPECT_FALSE(contact_aligned(ContactType::kConcentric, up, tilted(1.1)));
  EXPECT_TRUE(contact_aligned(ContactType::kPoint, up, tilted(90.0)));  // no direction to agree
  // A margin on the cosine tightens the check: 0.9 degrees passes bare, not with 1e-4.
  EXPECT_FALSE(contact_aligned(ContactType::kPlanar, up, -tilted(0.9), 1e-4));
}

}  // namespace
}  // namespace maintbot::model
