// A mating pair: what a part family is and does, one type per family. The graded
// peg in its block, a keyed connector in its receptacle, and an ISO metric screw
// in its tapped nut are the three; the scene, the episode and the CLI ask the
// pair instead of testing which field of the scene file is set. A fourth family
// is one more subclass, a case in makeMatingPair and a scene file
// (docs/scenes.md, "Adding a part family").
#pragma once

#include <memory>
#include <string>

#include "fitbench/common/json.h"
#include "fitbench/common/types.h"
#include "fitbench/meshes/part.h"
#include "fitbench/scenes/latch.h"

namespace fitbench::scenes {

// What a pair builds: the moving part, the fixed holder, and the summary the
// scene and the metrics read (sizes, target depth, chamfers, radial clearance).
struct MatingParts {
  std::shared_ptr<const meshes::Part> part, holder;
  meshes::PartPair geometry;  // its peg and block are moved into part and holder
};

class MatingPair {
 public:
  virtual ~MatingPair() = default;

  virtual std::string family() const = 0;      // "peg", "connector", "screw"
  virtual std::string partName() const = 0;    // "peg", "plug", "screw"
  virtual std::string holderName() const = 0;  // "block", "receptacle", "nut"

  // What an episode records and keys: the fit (a connector's or a thread's name),
  // the nominal size (0: none) and the realization ("nominal": exact geometry).
  virtual std::string fitName() const = 0;
  virtual double nominal_mm() const = 0;
  virtual std::string realizationName() const = 0;
  // Graded by an ISO 286 fit: episode options may set its fit, size and realization.
  virtual bool gradedByFit() const { return false; }

  // Builds the geometry (meshes: milliseconds to seconds).
  virtual MatingParts build() const = 0;
  // The part's central inertia in its own frame for its mass (default: a solid
  // cylinder or square prism of the part's size and length).
  virtual Matrix3 inertia(const MatingParts& parts, double mass_kg) const;

  // Success: the part at the holder's target depth (and latched, if the pair
  // latches), or, for a driven pair, the turns the threading monitor counts.
  virtual bool driven() const { return false; }
  virtual double pitch_m() const { return 0; }  // a driven pair's thread pitch
  // Whether a well-aligned part may slide on into the holder while it is seated
  // (not a screw: the thread holds it).
  virtual bool slidesWhenSeated() const { return true; }
  // The family's extras: a specified maximum insertion force (0: none) and a
  // spring latch (none by default).
  virtual double maxInsertionForce_N() const { return 0; }
  virtual std::unique_ptr<SpringLatch> makeLatch(double /*friction*/) const { return nullptr; }

  // The pair's own members of the mesh command's manifest.json.
  virtual void describe(const MatingParts& parts, JsonObject& manifest) const = 0;
};

// The pair a scene's `parts:` describes: a keyed connector if `connector` is
// named, a screw if `thread` is, else the graded peg of `parts` (with `latch`:
// whether a latching connector keeps its catch). Checks the names and the fit
// (cheap: builds no mesh); throws meshes::FitError naming the bad one, or
// InputError if both a connector and a thread are named.
std::unique_ptr<MatingPair> makeMatingPair(const meshes::PartPairSpec& parts, const std::string& connector = "",
                                           const std::string& thread = "", bool latch = true);

}  // namespace fitbench::scenes
