// The state of one build_assembly call, split over assembly_builder.cpp (fasteners, frames,
// masses) and contact_builder.cpp (features, contacts, storage, tools). Private to cad.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/cad/detail/assembly_builder.hpp"
#include "maintbot/cad/fasteners.hpp"

namespace maintbot::cad::internal {

inline constexpr double kDefaultDensity = 7850.0;  // kg/m³, steel

// Largest component positive: the sign of an axis that has no preferred sense.
[[nodiscard]] inline Vector3 canonical(const Vector3& d) {
  Eigen::Index i = 0;
  d.cwiseAbs().maxCoeff(&i);
  return d[i] < 0 ? Vector3(-d) : d;
}

class ModelBuilder {
 public:
  ModelBuilder(const std::vector<MeasuredSolid>& solids, const Touches& touches,
               const ExtentInFrame& extent, const ImportOptions& options, ImportReport report);
  [[nodiscard]] ImportResult build();

 private:
  struct Part {
    bool base = false;
    std::optional<FastenerName> fastener;
    std::size_t shank = 0;            // cylinder index (screws and bolts)
    std::optional<std::size_t> bolt;  // what a nut is on
    std::optional<IsoThread> thread;
    bool pitch_from_name = false;
    Vector3 z = Vector3::UnitZ();        // the way a fastener leaves (file frame)
    std::string how;                     // how it was recognised
    Vector3 origin_F = Vector3::Zero();  // component frame origin, mm, file frame
    std::map<std::string, std::size_t, std::less<>> features;  // by geometric key
  };

  void choose_bases();
  void classify_fasteners();
  void place_components();
  void add_contacts();
  void add_planar_contacts();
  void add_coaxial_contacts();
  void add_point_contacts();
  void place_assembly_and_storage();
  void add_tools();

  [[nodiscard]] const ComponentOverride* override_of(std::size_t i) const;
  [[nodiscard]] std::optional<std::size_t> shank_of(std::size_t s) const;
  [[nodiscard]] bool engaged(const CoaxialTouch& t) const;
  // The feature of component i with this key, made on first use (point and direction in the
  // file frame, mm; stored in the component frame, m).
  std::size_t feature(std::size_t i, const std::string& key, const std::string& name_stem,
                      model::FeatureType type, const Vector3& p_F, const Vector3& n_F,
                      double radius_mm = 0.0);
  void add_contact(model::Contact k, const std::string& stem, ContactReport measured);

  void applied(std::size_t i, std::string_view what);
  void found(std::string subject, std::string text) {
    result_.report.found.push_back({std::move(subject), std::move(text)});
  }
  void guessed(std::string subject, std::string text) {
    result_.report.guessed.push_back({std::move(subject), std::move(text)});
  }
  void to_decide(std::string subject, std::string text) {
    result_.report.to_decide.push_back({std::move(subject), std::move(text)});
  }

  const std::vector<MeasuredSolid>& solids_;
  const Touches& touches_;
  const ExtentInFrame& extent_;
  const ImportOptions& options_;
  std::vector<Part> parts_;
  ImportResult result_;
};

}  // namespace maintbot::cad::internal
