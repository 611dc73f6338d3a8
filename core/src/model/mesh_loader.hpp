// Reads triangle meshes (STL, OBJ, PLY, DAE, ... whatever assimp reads) into MeshData with
// crease-aware vertex normals.
#pragma once

#include "hs/model/robot_model.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace hs {

class MeshLoader {
 public:
  /// The mesh at `file`, scaled; cached by (path, scale). Throws InputError when it cannot be read.
  std::shared_ptr<const MeshData> load(const std::filesystem::path& file, const Vec3& scale);

 private:
  std::map<std::string, std::shared_ptr<const MeshData>> cache_;
};

/// Welds a triangle soup into an indexed mesh: corners share a vertex when they share a position and
/// their faces meet at less than `crease_deg`; each vertex normal averages those faces.
MeshData weld_triangles(const std::vector<Eigen::Vector3f>& soup, float crease_deg = 40.0f);

}  // namespace hs
