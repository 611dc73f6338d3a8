#include "mesh_loader.hpp"

#include "hs/common/error.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <unordered_map>

namespace hs {

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             std::vector<Eigen::Vector3f>& soup) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D v = transform * mesh->mVertices[face.mIndices[k]];
        soup.emplace_back(v.x, v.y, v.z);
      }
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], transform, soup);
}

struct PositionKey {
  std::int64_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

}  // namespace

MeshData weld_triangles(const std::vector<Eigen::Vector3f>& soup, float crease_deg) {
  MeshData out;
  const std::size_t n_tris = soup.size() / 3;
  std::vector<Eigen::Vector3f> face_normal(n_tris);
  for (std::size_t t = 0; t < n_tris; ++t) {
    const Eigen::Vector3f n = (soup[3 * t + 1] - soup[3 * t]).cross(soup[3 * t + 2] - soup[3 * t]);
    face_normal[t] = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::Zero();
  }
  // corners grouped by quantised position (0.01 mm)
  std::unordered_map<PositionKey, std::vector<std::size_t>, PositionHash> at;
  const auto key = [](const Eigen::Vector3f& p) {
    return PositionKey{std::llround(p.x() * 1e5), std::llround(p.y() * 1e5), std::llround(p.z() * 1e5)};
  };
  for (std::size_t c = 0; c < soup.size(); ++c) at[key(soup[c])].push_back(c);

  const float cos_crease = std::cos(crease_deg * static_cast<float>(kPi) / 180.0f);
  std::vector<std::uint32_t> corner_vertex(soup.size(), UINT32_MAX);
  for (std::size_t c = 0; c < soup.size(); ++c) {
    if (corner_vertex[c] != UINT32_MAX) continue;
    const Eigen::Vector3f& nc = face_normal[c / 3];
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    const auto& same = at[key(soup[c])];
    for (std::size_t o : same)
      if (face_normal[o / 3].dot(nc) >= cos_crease) sum += face_normal[o / 3];
    const auto index = static_cast<std::uint32_t>(out.vertices.size());
    out.vertices.push_back(soup[c]);
    out.normals.push_back(sum.norm() > 0 ? Eigen::Vector3f(sum.normalized()) : nc);
    // every corner at this position whose face is within the crease of c's face shares the vertex
    for (std::size_t o : same)
      if (corner_vertex[o] == UINT32_MAX && face_normal[o / 3].dot(nc) >= cos_crease) corner_vertex[o] = index;
  }
  out.indices.assign(corner_vertex.begin(), corner_vertex.end());
  for (const auto& v : out.vertices) out.bounds.extend(v);
  return out;
}

std::shared_ptr<const MeshData> MeshLoader::load(const std::filesystem::path& file, const Vec3& scale) {
  const std::string key = file.string() + "|" + std::to_string(scale.x()) + "," + std::to_string(scale.y()) +
                          "," + std::to_string(scale.z());
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  if (!std::filesystem::is_regular_file(file)) throw InputError({file.string()}, "mesh file not found");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw InputError({file.string()}, std::string("cannot read mesh: ") + importer.GetErrorString());
  std::vector<Eigen::Vector3f> soup;
  collect(scene, scene->mRootNode, aiMatrix4x4(), soup);
  if (soup.empty()) throw InputError({file.string()}, "mesh has no triangles");
  const Eigen::Vector3f s = scale.cast<float>();
  for (auto& p : soup) p = p.cwiseProduct(s);
  auto mesh = std::make_shared<const MeshData>(weld_triangles(soup));
  cache_.emplace(key, mesh);
  return mesh;
}

}  // namespace hs
