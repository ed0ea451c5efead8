// libFuzzer harness for the mesh reader's maintbot side (docs/fuzzing.md): the first byte picks
// the format (.stl, .obj, .gltf, .glb), the rest goes through assimp to read_mesh_buffer, and every
// part is welded, split into shells and checked; a closed shell is turned outward and fitted with
// cylinders, as the import does before it builds solids. A bad input must end in
// maintbot::InputError or a reported problem; a crash, a sanitizer report, any other exception
// (which escapes and aborts) or a hang is a finding. assimp is Debian's, uninstrumented.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "maintbot/cad/detail/mesh_reader.hpp"
#include "maintbot/cad/detail/triangle_mesh.hpp"
#include "maintbot/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace maintbot::cad::internal;
  if (size == 0) return 0;
  static constexpr std::array<std::string_view, 4> kExtensions{".stl", ".obj", ".gltf", ".glb"};
  const std::string_view ext = kExtensions[data[0] % kExtensions.size()];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const MeshFile mesh = read_mesh_buffer(bytes, ext, "fuzz" + std::string(ext));
    for (const MeshPart& part : mesh.parts) {
      for (TriangleMesh& shell : split_shells(weld(part.corners))) {
        if (closed_surface_problem(shell)) continue;
        if (signed_volume(shell) < 0.0) flip(shell);
        (void)fit_mesh_cylinders(shell, 0.5);  // kMinCylinderCoverage (solid_geometry.hpp)
      }
    }
  } catch (const maintbot::InputError&) {
  }
  return 0;
}
