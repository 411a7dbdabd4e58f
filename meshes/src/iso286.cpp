#include "fitbench/meshes/iso286.h"

#include <algorithm>
#include <array>
#include <limits>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

namespace fitbench::meshes {

namespace {

constexpr double kNA = std::numeric_limits<double>::quiet_NaN();  // not defined by the standard

// ISO 286-1:2010, table 1: main size ranges "over lo up to and including hi" (mm).
constexpr std::array<double, 14> kMainBounds = {0, 3, 6, 10, 18, 30, 50, 80, 120, 180, 250, 315, 400, 500};

// ISO 286-1:2010, table 1: standard tolerance grades IT1..IT16 (µm) per main range.
constexpr double kIT[16][13] = {
    {0.8, 1, 1, 1.2, 1.5, 1.5, 2, 2.5, 3.5, 4.5, 6, 7, 8},                                     // IT1
    {1.2, 1.5, 1.5, 2, 2.5, 2.5, 3, 4, 5, 7, 8, 9, 10},                                        // IT2
    {2, 2.5, 2.5, 3, 4, 4, 5, 6, 8, 10, 12, 13, 15},                                           // IT3
    {3, 4, 4, 5, 6, 7, 8, 10, 12, 14, 16, 18, 20},                                             // IT4
    {4, 5, 6, 8, 9, 11, 13, 15, 18, 20, 23, 25, 27},                                           // IT5
    {6, 8, 9, 11, 13, 16, 19, 22, 25, 29, 32, 36, 40},                                         // IT6
    {10, 12, 15, 18, 21, 25, 30, 35, 40, 46, 52, 57, 63},                                      // IT7
    {14, 18, 22, 27, 33, 39, 46, 54, 63, 72, 81, 89, 97},                                      // IT8
    {25, 30, 36, 43, 52, 62, 74, 87, 100, 115, 130, 140, 155},                                 // IT9
    {40, 48, 58, 70, 84, 100, 120, 140, 160, 185, 210, 230, 250},                              // IT10
    {60, 75, 90, 110, 130, 160, 190, 220, 250, 290, 320, 360, 400},                            // IT11
    {100, 120, 150, 180, 210, 250, 300, 350, 400, 460, 520, 570, 630},                         // IT12
    {140, 180, 220, 270, 330, 390, 460, 540, 630, 720, 810, 890, 970},                         // IT13
    {250, 300, 360, 430, 520, 620, 740, 870, 1000, 1150, 1300, 1400, 1550},                    // IT14
    {400, 480, 580, 700, 840, 1000, 1200, 1400, 1600, 1850, 2100, 2300, 2500},                 // IT15
    {600, 750, 900, 1100, 1300, 1600, 1900, 2200, 2500, 2900, 3200, 3600, 4000},               // IT16
};

// ISO 286-1:2010, tables 2 and 3: the intermediate size ranges of the fundamental
// deviations (upper bounds, mm).
constexpr std::array<double, 26> kSubBounds = {0,   3,   6,   10,  14,  18,  24,  30,  40,  50,  65,  80,  100,
                                               120, 140, 160, 180, 200, 225, 250, 280, 315, 355, 400, 450, 500};
constexpr int kNumSub = 25;
using Row = std::array<double, kNumSub>;

// Shafts a..h: upper deviation es (µm), ISO 286-1:2010 table 2 (signs applied below).
const std::map<std::string, Row>& shaftUpperTable() {
  static const std::map<std::string, Row> t = {
      {"a", {270, 270, 280, 290, 290, 300, 300, 310, 320, 340, 360, 380, 410, 460, 520, 580, 660, 740, 820, 920, 1050,
             1200, 1350, 1500, 1650}},
      {"b", {140, 140, 150, 150, 150, 160, 160, 170, 180, 190, 200, 220, 240, 260, 280, 310, 340, 380, 420, 480, 540,
             600, 680, 760, 840}},
      {"c", {60, 70, 80, 95, 95, 110, 110, 120, 130, 140, 150, 170, 180, 200, 210, 230, 240, 260, 280, 300, 330, 360,
             400, 440, 480}},
      // cd, ef, fg: tabulated up to 10 mm only.
      {"cd", {34, 46, 56, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA,
              kNA, kNA, kNA}},
      {"d", {20, 30, 40, 50, 50, 65, 65, 80, 80, 100, 100, 120, 120, 145, 145, 145, 170, 170, 170, 190, 190, 210, 210,
             230, 230}},
      {"e", {14, 20, 25, 32, 32, 40, 40, 50, 50, 60, 60, 72, 72, 85, 85, 85, 100, 100, 100, 110, 110, 125, 125, 135,
             135}},
      {"ef", {10, 14, 18, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA,
              kNA, kNA, kNA}},
      {"f", {6, 10, 13, 16, 16, 20, 20, 25, 25, 30, 30, 36, 36, 43, 43, 43, 50, 50, 50, 56, 56, 62, 62, 68, 68}},
      {"fg", {4, 6, 8, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA,
              kNA, kNA, kNA}},
      {"g", {2, 4, 5, 6, 6, 7, 7, 9, 9, 10, 10, 12, 12, 14, 14, 14, 15, 15, 15, 17, 17, 18, 18, 20, 20}},
      {"h", {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}},
  };
  return t;
}

// Shafts j..zc: lower deviation ei (µm), ISO 286-1:2010 tables 2 and 3.
// j depends on the grade (j5/j6, j7, j8); k has one row for IT4..IT7 and is 0
// otherwise.
const std::map<std::string, Row>& shaftLowerTable() {
  static const std::map<std::string, Row> t = {
      {"j5", {-2, -2, -2, -3, -3, -4, -4, -5, -5, -7, -7, -9, -9, -11, -11, -11, -13, -13, -13, -16, -16, -18, -18, -20,
              -20}},
      {"j7", {-4, -4, -5, -6, -6, -8, -8, -10, -10, -12, -12, -15, -15, -18, -18, -18, -21, -21, -21, -26, -26, -28, -28,
              -32, -32}},
      {"j8", {-6, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA, kNA,
              kNA, kNA, kNA, kNA}},
      {"k", {0, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 5, 5}},
      {"m", {2, 4, 6, 7, 7, 8, 8, 9, 9, 11, 11, 13, 13, 15, 15, 15, 17, 17, 17, 20, 20, 21, 21, 23, 23}},
      {"n", {4, 8, 10, 12, 12, 15, 15, 17, 17, 20, 20, 23, 23, 27, 27, 27, 31, 31, 31, 34, 34, 37, 37, 40, 40}},
      {"p", {6, 12, 15, 18, 18, 22, 22, 26, 26, 32, 32, 37, 37, 43, 43, 43, 50, 50, 50, 56, 56, 62, 62, 68, 68}},
      {"r", {10, 15, 19, 23, 23, 28, 28, 34, 34, 41, 43, 51, 54, 63, 65, 68, 77, 80, 84, 94, 98, 108, 114, 126, 132}},
      {"s", {14, 19, 23, 28, 28, 35, 35, 43, 43, 53, 59, 71, 79, 92, 100, 108, 122, 130, 140, 158, 170, 190, 208, 232,
             252}},
      {"t", {kNA, kNA, kNA, kNA, kNA, kNA, 41, 48, 54, 66, 75, 91, 104, 122, 134, 146, 166, 180, 196, 218, 240, 268, 294,
             330, 360}},
      {"u", {18, 23, 28, 33, 33, 41, 48, 60, 70, 87, 102, 124, 144, 170, 190, 210, 236, 258, 284, 315, 350, 390, 435,
             490, 540}},
      {"v", {kNA, kNA, kNA, kNA, 39, 47, 55, 68, 81, 102, 120, 146, 172, 202, 228, 252, 284, 310, 340, 385, 425, 475,
             530, 595, 660}},
      {"x", {20, 28, 34, 40, 45, 54, 64, 80, 97, 122, 146, 178, 210, 248, 280, 310, 350, 385, 425, 475, 525, 590, 660,
             740, 820}},
      {"y", {kNA, kNA, kNA, kNA, kNA, 63, 75, 94, 114, 144, 174, 214, 254, 300, 340, 380, 425, 470, 520, 580, 650, 730,
             820, 920, 1000}},
      {"z", {26, 35, 42, 50, 60, 73, 88, 112, 136, 172, 210, 258, 310, 365, 415, 465, 520, 575, 640, 710, 790, 900,
             1000, 1100, 1250}},
      {"za", {32, 42, 52, 64, 77, 98, 118, 148, 180, 226, 274, 335, 400, 470, 535, 600, 670, 740, 820, 920, 1000, 1150,
              1300, 1450, 1600}},
      {"zb", {40, 50, 67, 90, 108, 136, 160, 200, 242, 300, 360, 445, 525, 620, 700, 780, 880, 960, 1050, 1200, 1300,
              1500, 1650, 1850, 2100}},
      {"zc", {60, 80, 97, 130, 150, 188, 218, 274, 325, 405, 480, 585, 690, 800, 900, 1000, 1150, 1250, 1350, 1550,
              1700, 1900, 2100, 2400, 2600}},
  };
  return t;
}

// Holes J6..J8: upper deviation ES (µm), ISO 286-1:2010 table 3.
const std::map<int, Row>& holeJTable() {
  static const std::map<int, Row> t = {
      {6, {2, 5, 5, 6, 6, 8, 8, 10, 10, 13, 13, 16, 16, 18, 18, 18, 22, 22, 22, 25, 25, 29, 29, 33, 33}},
      {7, {4, 6, 8, 10, 10, 12, 12, 14, 14, 18, 18, 22, 22, 26, 26, 26, 30, 30, 30, 36, 36, 39, 39, 43, 43}},
      {8, {6, 10, 12, 15, 15, 20, 20, 24, 24, 28, 28, 34, 34, 41, 41, 41, 47, 47, 47, 55, 55, 60, 60, 66, 66}},
  };
  return t;
}

void checkSize(double D) {
  if (!std::isfinite(D) || D < 1.0 || D > 500.0) {
    std::ostringstream os;
    os << "nominal size " << D << " mm is out of range (ISO 286 tables here cover 1 to 500 mm)";
    throw FitError(os.str());
  }
}

int rangeIndex(const double* bounds, int n_ranges, double D) {
  for (int i = 0; i < n_ranges; ++i)
    if (D <= bounds[i + 1]) return i;  // "over bounds[i] up to and including bounds[i+1]"
  return n_ranges - 1;
}

int mainRange(double D) { return rangeIndex(kMainBounds.data(), 13, D); }
int subRange(double D) { return rangeIndex(kSubBounds.data(), kNumSub, D); }

double lookup(const Row& row, double D, const ToleranceClass& tc) {
  const double v = row[subRange(D)];
  if (std::isnan(v)) {
    std::ostringstream os;
    os << "tolerance class " << tc.str() << " is not defined by ISO 286 for a nominal size of " << D << " mm";
    throw FitError(os.str());
  }
  return v;
}

bool isHoleLetters(const std::string& s) {
  static const char* k[] = {"A", "B", "C", "CD", "D", "E", "EF", "F", "FG", "G", "H", "JS", "J", "K",
                            "M", "N", "P", "R", "S", "T", "U", "V", "X", "Y", "Z", "ZA", "ZB", "ZC"};
  for (const char* x : k)
    if (s == x) return true;
  return false;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Shaft fundamental deviation: es for a..h, ei for j..zc (µm), sign included.
double shaftFundamental(const std::string& l, int grade, double D, const ToleranceClass& tc, bool* is_upper) {
  const auto& up = shaftUpperTable();
  if (auto it = up.find(l); it != up.end()) {
    if ((l == "a" || l == "b") && D <= 1.0) throw FitError("tolerance class " + tc.str() + " needs a size over 1 mm");
    *is_upper = true;
    return -lookup(it->second, D, tc);
  }
  *is_upper = false;
  const auto& lo = shaftLowerTable();
  if (l == "j") {
    const char* key = (grade == 5 || grade == 6) ? "j5" : grade == 7 ? "j7" : grade == 8 ? "j8" : nullptr;
    if (!key) throw FitError("tolerance class " + tc.str() + ": ISO 286 defines j only for grades 5 to 8");
    return lookup(lo.at(key), D, tc);
  }
  if (l == "k") return (grade >= 4 && grade <= 7) ? lookup(lo.at("k"), D, tc) : 0.0;
  if (auto it = lo.find(l); it != lo.end()) return lookup(it->second, D, tc);
  throw FitError("unknown shaft tolerance letter '" + l + "'");
}

}  // namespace

double standardTolerance_um(int grade, double D) {
  checkSize(D);
  if (grade < 1 || grade > 16) throw FitError("tolerance grade IT" + std::to_string(grade) + " is not covered (IT1..IT16)");
  return kIT[grade - 1][mainRange(D)];
}

ToleranceClass ToleranceClass::parse(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
  const std::string letters = text.substr(0, i);
  const std::string digits = text.substr(i);
  if (letters.empty() || digits.empty() || digits.size() > 2 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    throw FitError("'" + text + "' is not a tolerance class (expected letters then a grade, e.g. H7 or g6)");
  ToleranceClass tc;
  tc.letters = letters;
  tc.grade = std::stoi(digits);
  std::string upper = letters;
  for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (letters == upper && isHoleLetters(upper)) {
    tc.is_hole = true;
  } else if (letters == lower(letters) && isHoleLetters(upper)) {
    tc.is_hole = false;
  } else {
    throw FitError("'" + text + "': unknown tolerance letters '" + letters +
                   "' (holes A..ZC in capitals, shafts a..zc in lower case)");
  }
  if (tc.grade < 1 || tc.grade > 16) throw FitError("'" + text + "': grade must be 1..16");
  return tc;
}

Deviations limitDeviations(const ToleranceClass& tc, double D) {
  const double IT = standardTolerance_um(tc.grade, D);
  const std::string l = lower(tc.letters);
  Deviations d;
  if (l == "js") {
    // ±IT/2; for grades 7..11 an odd IT is rounded to the even value below
    // (ISO 286-1:2010, 5.3.3.2) so that the deviations are whole micrometres.
    double half = IT / 2.0;
    if (tc.grade >= 7 && tc.grade <= 11 && std::fmod(IT, 2.0) == 1.0) half = (IT - 1.0) / 2.0;
    d.lower_um = -half;
    d.upper_um = half;
    return d;
  }
  if (!tc.is_hole) {
    bool is_upper = false;
    const double fd = shaftFundamental(l, tc.grade, D, tc, &is_upper);
    if (is_upper) {
      d.upper_um = fd;
      d.lower_um = fd - IT;
    } else {
      d.lower_um = fd;
      d.upper_um = fd + IT;
    }
    return d;
  }
  // Holes. A..H: EI = -es of the shaft of the same letter.
  if (shaftUpperTable().count(l)) {
    bool is_upper = false;
    d.lower_um = -shaftFundamental(l, tc.grade, D, tc, &is_upper);
    d.upper_um = d.lower_um + IT;
    return d;
  }
  // J: tabulated.
  if (l == "j") {
    auto it = holeJTable().find(tc.grade);
    if (it == holeJTable().end()) throw FitError("tolerance class " + tc.str() + ": ISO 286 defines J only for grades 6 to 8");
    d.upper_um = lookup(it->second, D, tc);
    d.lower_um = d.upper_um - IT;
    return d;
  }
  // K..ZC: ES = -ei (general rule), or ES = -ei + Δ (special rule) for K, M, N up
  // to IT8 and P..ZC up to IT7, sizes over 3 mm; Δ = IT_n - IT_(n-1).
  // N above IT8 (over 3 mm) has ES = 0. K uses the IT4..IT7 value of k throughout.
  const bool kmn = (l == "k" || l == "m" || l == "n");
  bool is_upper = false;
  const int shaft_grade = (l == "k") ? 6 : tc.grade;
  const double ei = shaftFundamental(l, shaft_grade, D, tc, &is_upper);
  const bool special = D > 3.0 && ((kmn && tc.grade <= 8) || (!kmn && tc.grade <= 7)) && tc.grade >= 3;
  const double delta = special ? IT - standardTolerance_um(tc.grade - 1, D) : 0.0;
  double ES = -ei + delta;
  if (l == "k" && tc.grade > 8) ES = 0.0;
  if (l == "n" && tc.grade > 8 && D > 3.0) ES = 0.0;
  d.upper_um = ES;
  d.lower_um = ES - IT;
  return d;
}

const char* toString(FitKind k) {
  switch (k) {
    case FitKind::kClearance: return "clearance";
    case FitKind::kTransition: return "transition";
    case FitKind::kInterference: return "interference";
  }
  return "?";
}

Fit evaluateFit(const std::string& designation, double D) {
  checkSize(D);
  const auto slash = designation.find('/');
  if (slash == std::string::npos || designation.find('/', slash + 1) != std::string::npos)
    throw FitError("'" + designation + "' is not a fit designation (expected HOLE/shaft, e.g. H7/h6)");
  Fit f;
  f.designation = designation;
  f.nominal_mm = D;
  f.hole = ToleranceClass::parse(designation.substr(0, slash));
  f.shaft = ToleranceClass::parse(designation.substr(slash + 1));
  if (!f.hole.is_hole) throw FitError("'" + designation + "': the hole class comes first, in capitals (e.g. H7)");
  if (f.shaft.is_hole) throw FitError("'" + designation + "': the shaft class comes second, in lower case (e.g. h6)");
  f.hole_um = limitDeviations(f.hole, D);
  f.shaft_um = limitDeviations(f.shaft, D);
  f.min_clearance_um = f.hole_um.lower_um - f.shaft_um.upper_um;
  f.max_clearance_um = f.hole_um.upper_um - f.shaft_um.lower_um;
  f.kind = f.min_clearance_um >= 0.0   ? FitKind::kClearance
           : f.max_clearance_um <= 0.0 ? FitKind::kInterference
                                       : FitKind::kTransition;
  return f;
}

}  // namespace fitbench::meshes
