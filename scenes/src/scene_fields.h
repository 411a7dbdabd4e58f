// The scene file's sections as field tables (internal to scenes/): each key is
// written once, with its range row when it is a number (unit and why), and its
// reader; the table gives the section's known keys, the read, the range the
// reader enforces and `fitbench ranges` prints (scene_ranges.h), and the checks
// across fields (a section's `check`).
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "fitbench/common/ranges.h"
#include "fitbench/scenes/compliance.h"
#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/yaml_reader.h"

namespace fitbench::scenes::detail {

// What a reader may need besides the node: the scene file's directory (relative
// paths), and what a section reads before another section applies it.
struct SceneContext {
  std::string dir;
  std::string tool_mount = "grasp";
  BoltedAdapter adapter;
  JointSide friction_side_given = JointSide::kLink;  // before compliance.joint.friction.side
};

// One key of a section.
struct SceneField {
  std::string key;
  Range range{nullptr, 0, 0, false, "", ""};  // field == nullptr: not a number
  std::function<void(const YamlReader&, const YAML::Node& section, SceneContext&, PegInHoleConfig&)> read;
};

struct SceneSection {
  std::string name;                  // dotted, e.g. "compliance.joint"
  std::vector<SceneField> fields;    // in reading order (a field may use one read before it)
  std::vector<std::string> nested;   // keys that are sections of their own ("compliance": joint, drive, ...)
  // Checks across the section's fields (and earlier sections), after its reads.
  std::function<void(const YamlReader&, const YAML::Node& root, const YAML::Node& section, SceneContext&, PegInHoleConfig&)> check;
  std::string not_a_map;             // the error when the section is present but not a mapping ("": the reader's)
};

// Every section of a scene file, in reading order (nested sections after their parent).
const std::vector<SceneSection>& sceneSections();

// Reads the whole tree (after the overrides were applied) into `c`.
void readScene(const YamlReader& r, const YAML::Node& root, SceneContext& ctx, PegInHoleConfig& c);

}  // namespace fitbench::scenes::detail
