#include "maintbot/cad/detail/mesh_reader.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cctype>

#include "maintbot/core/error.hpp"

namespace maintbot::cad::internal {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& why) {
  throw InputError({file, 0, 0}, why);
}

std::string format_of(std::string_view ext) {
  if (ext == ".stl") return "STL";
  if (ext == ".obj") return "OBJ";
  return "glTF";
}

// Triangulated, points and lines removed, the scene checked for broken indices.
constexpr unsigned kPostProcess =
    aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;

void configure(Assimp::Importer& importer) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

std::string material_name(const aiScene& scene, const aiMesh& mesh) {
  if (mesh.mMaterialIndex >= scene.mNumMaterials) return {};
  aiString name;
  if (scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) != AI_SUCCESS) return {};
  std::string s = name.C_Str();
  return s == AI_DEFAULT_MATERIAL_NAME ? std::string() : s;
}

class SceneWalker {
 public:
  SceneWalker(const aiScene& scene, std::vector<MeshPart>& out) : scene_(scene), out_(out) {}

  void walk(const aiNode& node, const aiMatrix4x4& parent, const std::string& path,
            const std::vector<int>& index_path, int depth) {
    if (depth > kMaxDepth) return;  // a scene deeper than any real one: a malformed file
    const aiMatrix4x4 here = parent * node.mTransformation;
    std::string name = node.mName.C_Str();
    MeshPart part;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      if (node.mMeshes[m] >= scene_.mNumMeshes) continue;
      const aiMesh& mesh = *scene_.mMeshes[node.mMeshes[m]];
      if (name.empty()) name = mesh.mName.C_Str();
      if (part.material.empty()) part.material = material_name(scene_, mesh);
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;
        for (unsigned k = 0; k < 3; ++k) {
          if (face.mIndices[k] >= mesh.mNumVertices) break;
          const aiVector3D p = here * mesh.mVertices[face.mIndices[k]];
          part.corners.emplace_back(p.x, p.y, p.z);
        }
        part.corners.resize(part.corners.size() / 3 * 3);  // a broken face leaves no corner
      }
    }
    const std::string own = path.empty() ? name : path + "/" + name;
    if (!part.corners.empty()) {
      part.name = name;
      part.path = own;
      part.index_path = index_path;
      out_.push_back(std::move(part));
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) {
      std::vector<int> child = index_path;
      child.push_back(static_cast<int>(c) + 1);
      walk(*node.mChildren[c], here, own, child, depth + 1);
    }
  }

  static constexpr int kMaxDepth = 256;

 private:
  const aiScene& scene_;
  std::vector<MeshPart>& out_;
};

// Bytes in memory reach no file: a glTF's external buffers or an OBJ's material library are
// missing instead of read from wherever their names point.
class NoFiles : public Assimp::IOSystem {
 public:
  bool Exists(const char* /*file*/) const override { return false; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* /*file*/, const char* /*mode*/) override { return nullptr; }
  void Close(Assimp::IOStream* stream) override { delete stream; }
};

bool holds_faces(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    if (scene.mMeshes[m] != nullptr && scene.mMeshes[m]->mNumFaces > 0 &&
        scene.mMeshes[m]->mNumVertices > 0) {
      return true;
    }
  }
  return false;
}

// The file read without post-processing, so that an empty scene is told apart from a broken one
// (assimp's validation refuses both), then validated and triangulated.
MeshFile from_scene(const aiScene* scene, Assimp::Importer& importer, std::string_view ext,
                    const std::string& file) {
  const std::string format = format_of(ext);
  const auto unreadable = [&] {
    fail(file,
         fmt::format("not a readable {} file (assimp: {})", format, importer.GetErrorString()));
  };
  if (scene == nullptr) unreadable();
  if (!holds_faces(*scene)) fail(file, "empty scene: the file holds no triangle");
  scene = importer.ApplyPostProcessing(kPostProcess);
  if (scene == nullptr) unreadable();
  MeshFile out;
  out.format = format;
  if (format == "glTF") {
    out.metres_per_unit = 1.0;  // glTF 2.0 spec, "Coordinate System and Units"
    out.y_up = true;
  }
  if (scene->mRootNode != nullptr) {
    SceneWalker(*scene, out.parts).walk(*scene->mRootNode, aiMatrix4x4(), "", {1}, 0);
  }
  if (out.parts.empty()) fail(file, "empty scene: the file holds no triangle");
  return out;
}

}  // namespace

bool is_mesh_extension(std::string_view ext) {
  return ext == ".stl" || ext == ".obj" || ext == ".gltf" || ext == ".glb";
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

MeshFile read_mesh_file(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) fail(file.string(), "cannot read the file");
  if (std::filesystem::file_size(file, ec) == 0)
    fail(file.string(), "empty scene: the file is empty");
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFile(file.string(), 0);
  return from_scene(scene, importer, ext, file.string());
}

MeshFile read_mesh_buffer(std::string_view bytes, std::string_view ext, const std::string& file) {
  if (bytes.empty()) fail(file, "empty scene: the file is empty");
  Assimp::Importer importer;
  configure(importer);
  importer.SetIOHandler(new NoFiles);  // the importer owns it
  const std::string hint(ext.substr(ext.empty() ? 0 : 1));
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint.c_str());
  return from_scene(scene, importer, ext, file);
}

}  // namespace maintbot::cad::internal
