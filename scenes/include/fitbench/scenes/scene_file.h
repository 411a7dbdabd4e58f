// Scene descriptions in YAML (scenes/*.yaml). Every field is validated; an error
// names the file, the line and the key.
#pragma once

#include <stdexcept>
#include <string>

#include "fitbench/scenes/peg_in_hole.h"

namespace fitbench::scenes {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a peg-in-hole scene file. Throws SceneError.
PegInHoleConfig loadPegInHoleScene(const std::string& path);

// The directory holding the shipped scenes, and the path of a scene by name
// ("peg_in_hole" -> <dir>/peg_in_hole.yaml). Throws SceneError if there is none.
std::string sceneDirectory();
std::string scenePath(const std::string& name_or_path);

}  // namespace fitbench::scenes
