// What a scene builds from its parts alone, built once per process and shared
// by the episodes whose parts are the same (private header).
//
// A suite's episodes mostly differ by start, controller and perturbation, not by
// part: their meshes, mass properties, contact samples and probe trees are the
// same to the bit. They are kept in a small most-recently-used list keyed by
// every input that builds them (the pair's spec, connector, thread, latch and the
// sample spacings), at most 8 of them, so memory stays flat as suites grow; the parts are
// immutable, so two workers may share them.
#pragma once

#include <memory>
#include <string>

#include "fitbench/common/types.h"
#include "fitbench/controllers/robot_model.h"
#include "fitbench/scenes/mating_pair.h"
#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/sample_tree.h"

namespace fitbench::scenes::detail {

struct PartAssets {
  MatingParts built;  // geometry's peg and block are null: they are `part` and `holder`
  double part_volume_m3 = 0;
  Vector3 part_centroid_P = Vector3::Zero();
  // The contact samples of each part (GradedPartShape's), and the probes of
  // measurePenetration: the part's dense samples and the holder's near the hole.
  std::shared_ptr<const SampleTree> part_contact, holder_contact, part_probe, holder_probe;
};

// The key of everything PartAssets holds for this configuration.
std::string partAssetsKey(const PegInHoleConfig& config);

// The assets of `config`'s parts, from the cache or built by `pair` (which
// makeMatingPair made from the same configuration). `fresh` builds them anew
// and leaves the cache as it was (tests compare the two).
std::shared_ptr<const PartAssets> partAssets(const PegInHoleConfig& config, const MatingPair& pair,
                                             bool fresh = false);

// RobotModel::fromUrdfFile with the default options but these links, parsed
// once per file text.
std::shared_ptr<const controllers::RobotModel> cachedRobotModel(const std::string& urdf_path,
                                                                const std::string& sensor_link,
                                                                const std::string& tool_link);

// How many asset builds the cache has served and made (for tests).
struct PartAssetsStats {
  long hits = 0, builds = 0;
};
PartAssetsStats partAssetsStats();

}  // namespace fitbench::scenes::detail
