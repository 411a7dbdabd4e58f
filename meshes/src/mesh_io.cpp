#include "fitbench/meshes/mesh_io.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <array>
#include <map>
#include <memory>
#include <vector>
#include <stdexcept>

namespace fitbench::meshes {

void exportMesh(const TriangleMesh& mesh, const std::string& path, const std::string& format, const std::string& name) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mName = aiString(name);
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMaterials = 1;
  auto* m = new aiMesh();
  m->mName = aiString(name);
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const auto& v = mesh.vertices[i];
    m->mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z()));
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) m->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
  }
  scene->mMeshes = new aiMesh*[1]{m};
  scene->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mRootNode->mNumMeshes = 1;
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format, path) != aiReturn_SUCCESS)
    throw std::runtime_error(path + ": assimp could not export as '" + format + "': " + exporter.GetErrorString());
}

TriangleMesh importMesh(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || scene->mNumMeshes == 0) throw std::runtime_error(path + ": cannot import mesh: " + importer.GetErrorString());
  // Weld vertices by position: STL repeats them per face with a face normal,
  // which keeps assimp's JoinIdenticalVertices from joining them.
  TriangleMesh out;
  std::map<std::array<double, 3>, int> index;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    std::vector<int> remap(m->mNumVertices);
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const std::array<double, 3> key = {m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z};
      auto [it, inserted] = index.emplace(key, static_cast<int>(out.vertices.size()));
      if (inserted) out.vertices.emplace_back(key[0], key[1], key[2]);
      remap[i] = it->second;
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f)
      if (m->mFaces[f].mNumIndices == 3)
        out.addTriangle(remap[m->mFaces[f].mIndices[0]], remap[m->mFaces[f].mIndices[1]], remap[m->mFaces[f].mIndices[2]]);
  }
  return out;
}

}  // namespace fitbench::meshes
