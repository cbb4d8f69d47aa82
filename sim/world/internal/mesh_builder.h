// Triangle soup grouped by material, each triangle tagged with the object it belongs to;
// shape helpers (oriented boxes, prisms, blobs, quads) emit into it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace whiteout::sim::internal {

struct MaterialMesh {
  std::vector<float> vertices;     // x y z triples, local frame
  std::vector<uint32_t> indices;   // triangle vertex triples
  std::vector<uint32_t> object_of_triangle;
};

class MeshBuilder {
 public:
  explicit MeshBuilder(int num_materials) : meshes_(static_cast<size_t>(num_materials)) {}

  void SetObject(uint32_t object_id) { object_ = object_id; }

  uint32_t AddVertex(int material, const Eigen::Vector3d& p);
  void AddTriangle(int material, uint32_t a, uint32_t b, uint32_t c);
  void AddQuad(int material, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const Eigen::Vector3d& c, const Eigen::Vector3d& d);
  // Box with its base centred at `base`, axis x along `forward` (unit, horizontal),
  // sizes (length along forward, width, height).
  void AddBox(int material, const Eigen::Vector3d& base, const Eigen::Vector2d& forward,
              double length, double width, double height);
  // Vertical n-sided prism (trunks, poles).
  void AddPrism(int material, const Eigen::Vector3d& base, double radius, double height,
                int sides);
  // Prism between two arbitrary points (branches, pole arms).
  void AddStrut(int material, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                double radius, int sides);
  // Irregular ellipsoidal blob (an icosphere subdivided once, radially jittered).
  void AddBlob(int material, const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
               double jitter, uint64_t seed);

  std::vector<MaterialMesh>& meshes() { return meshes_; }

 private:
  std::vector<MaterialMesh> meshes_;
  uint32_t object_ = 0;
};

}  // namespace whiteout::sim::internal
