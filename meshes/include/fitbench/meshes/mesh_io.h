// Mesh export and import with assimp. Files are in metres.
#pragma once

#include <string>

#include "fitbench/meshes/mesh.h"

namespace fitbench::meshes {

// Format by assimp exporter id: "stl" (ASCII STL), "stlb", "obj", "glb2" (glTF 2 binary).
// Throws std::runtime_error naming the file.
void exportMesh(const TriangleMesh& mesh, const std::string& path, const std::string& format,
                const std::string& name = "part");
// Reads any format assimp imports, joining identical vertices.
TriangleMesh importMesh(const std::string& path);

}  // namespace fitbench::meshes
