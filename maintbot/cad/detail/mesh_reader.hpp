// STL, OBJ and glTF read through assimp (Debian's libassimp 5.2): every scene node that holds
// triangles becomes one part, named by the node (else its first mesh), its triangles placed by the
// node transforms composed, in the file's units and axes. Points and lines are dropped. assimp
// stays inside mesh_reader.cpp. Private to cad.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::cad::internal {

struct MeshPart {
  std::string name;              // the node's (else the mesh's) name, "" if the file has none
  std::string path;              // names along the scene tree, "/"-separated
  std::vector<int> index_path;   // 1-based position at every level (a stable tiebreak)
  std::string material;          // the first mesh's material name, "" if none
  std::vector<Vector3> corners;  // three per triangle, file units and frame
};

struct MeshFile {
  std::string format;  // "STL", "OBJ" or "glTF"
  // Metres per file unit when the format fixes it (glTF: metres), nullopt when it has no units.
  std::optional<double> metres_per_unit;
  bool y_up = false;  // glTF: +Y is up (the model's up is +Z)
  std::vector<MeshPart> parts;
};

// .stl, .obj, .gltf, .glb (any case).
[[nodiscard]] bool is_mesh_extension(std::string_view lower_extension);

// The file's extension in lower case (".STEP" is ".step"), as the readers choose by it.
[[nodiscard]] std::string lower_extension(const std::filesystem::path& file);

// Throws InputError naming the file: one assimp cannot read, or a scene without a triangle.
[[nodiscard]] MeshFile read_mesh_file(const std::filesystem::path& file);

// The same from bytes in memory, the format from `lower_extension` (".stl" ...); errors name
// `file` (the fuzz harness's entry).
[[nodiscard]] MeshFile read_mesh_buffer(std::string_view bytes, std::string_view lower_extension,
                                        const std::string& file);

}  // namespace maintbot::cad::internal
