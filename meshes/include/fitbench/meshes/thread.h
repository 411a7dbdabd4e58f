// ISO metric threads: a screw (external thread, tolerance class 6g) and a tapped
// hole in a nut block (internal thread, 6H), with a real helical thread.
//
// Sizes: ISO 261 coarse pitches (M4 0.7, M5 0.8, M6 1, M8 1.25, M10 1.5,
// M12 1.75 mm). Profile: ISO 68-1 basic profile (60°, fundamental triangle height
// H = √3/2 P; crest flat P/8 at the major diameter of the screw, root flat P/4 at
// its minor diameter; the nut's complement). Tolerances: ISO 965-1 formulas for
// grade 6 (Td = 180 P^(2/3) − 3.15 P^(−1/2), Td2 = 90 P^0.4 d^0.1,
// TD2 = 1.32 Td2, TD1 = 433 P − 190 P^1.22 (P < 1) or 230 P^0.7 (P >= 1), d the
// geometric mean of the diameter range; es(g) = −(15 + 11 P), EI(H) = 0, all µm),
// realized at the middle of each zone. The formulas, not the standard's rounded
// tables, are used.
//
// Frames: the screw's origin is the centre of its tip face, z along the screw
// (material 0 <= z <= length); the nut's origin is the centre of its top face, z
// out of it (material -height <= z <= 0). The thread is right-handed: the screw's
// helix advances +P along z per turn of +2π about z.
//
// Exact geometry: the signed distance is exact in the axial section through the
// point (the thread profile as a periodic polyline in (r, z) at that angle); the
// true distance to the helicoid is smaller by at most the factor cos λ, λ the lead
// angle (λ = atan(P / (π d2)): 3.4° for M6, 0.18 % of the distance). The screw has
// a 45° lead-in chamfer from its root diameter at the tip; the hole a 90°
// countersink to 1.05 d at the top face (common practice; cone and thread combine
// by max of their distances). In the mesh, the cone's cut of the thread is linear
// between helical rows (up to P/8 off there); elsewhere the error is the chord
// sagitta.
#pragma once

#include <memory>
#include <string>

#include "fitbench/meshes/part.h"

namespace fitbench::meshes {

struct MetricThread {
  std::string name;  // "M6"
  double d_mm = 0;   // nominal (basic major) diameter
  double P_mm = 0;   // pitch
};
MetricThread metricCoarseThread(const std::string& name);  // throws FitError

struct ThreadDiameters {  // realized, mm
  double screw_major, screw_pitch, screw_root;
  double nut_minor, nut_pitch, nut_root;
};
ThreadDiameters threadDiameters(const MetricThread& t);

struct ThreadedPair {
  MetricThread thread;
  ThreadDiameters diameters;
  double pitch_m = 0;
  // Axial play between the flanks when the screw is centred (each side), and the
  // radial clearance at the pitch diameter.
  double flank_clearance_m = 0, pitch_radial_clearance_m = 0;
  std::unique_ptr<Part> screw, nut;
};

// A screw of `length_m` and a nut block of height `height_m` (outer radius
// `outer_radius_m`), meshed with `segments` around and the thread resolved by
// vertices on the profile's corners along helices.
ThreadedPair makeThreadedPair(const std::string& name, double length_m = 0.012, double height_m = 0.008,
                              double outer_radius_m = 0.008, int segments = 0);

}  // namespace fitbench::meshes
