// FCL helpers for the tests.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <memory>

#include "fitbench/meshes/mesh.h"

namespace fitbench::testing {

inline std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> toFcl(const meshes::TriangleMesh& m) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> v(m.vertices.begin(), m.vertices.end());
  std::vector<fcl::Triangle> t;
  for (const auto& tri : m.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
  model->beginModel();
  model->addSubModel(v, t);
  model->endModel();
  return model;
}

}  // namespace fitbench::testing
