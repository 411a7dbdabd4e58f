#include "fitbench/scenes/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "fitbench/scenes/scene_file.h"
#include "fitbench/common/text.h"

namespace fitbench::scenes {

namespace {
std::string lineOf(const YAML::Node& n) {
  return n.IsDefined() && n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "";
}
}  // namespace

YamlReader::YamlReader(std::string file, Raise raise, const std::vector<Range>* table,
                       const std::vector<SceneOverride>* overrides)
    : file_(std::move(file)), raise_(raise), table_(table), overrides_(overrides) {}

void YamlReader::raise(const std::string& message) const {
  raise_(message);
  throw InputError(message);  // a Raise that returned
}

void YamlReader::fail(const std::string& what) const { raise(file_ + ": " + what); }

void YamlReader::fail(const YAML::Node& n, const std::string& field, const std::string& what) const {
  if (overrides_ && n.IsDefined() && n.Mark().line < 0) {  // a node an override made: name the override
    for (auto it = overrides_->rbegin(); it != overrides_->rend(); ++it)
      if (field == it->key || field.rfind(it->key + ".", 0) == 0 || it->key.rfind(field + ".", 0) == 0 ||
          field.rfind(it->key + "[", 0) == 0)
        fail("--set " + it->text() + ": " + field + ": " + what);
  }
  raise(file_ + lineOf(n) + ": " + field + ": " + what);
}

namespace {
void rejectDuplicates(const YamlReader& r, const YAML::Node& node) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& e : node) {
      const std::string key = e.first.IsScalar() ? e.first.Scalar() : "(complex key)";
      if (auto [it, fresh] = seen.emplace(key, e.first.Mark().line + 1); !fresh)
        r.fail(e.first, key, "duplicated key (first at line " + std::to_string(it->second) + ")");
      rejectDuplicates(r, e.second);
    }
  } else if (node.IsSequence()) {
    for (const auto& e : node) rejectDuplicates(r, e);
  }
}
}  // namespace

YAML::Node YamlReader::load() const {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file_, ec)) fail("no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file_);
  } catch (const YAML::BadFile&) {
    fail("cannot open the file");
  } catch (const YAML::Exception& e) {
    raise(file_ + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  rejectDuplicates(*this, root);
  return root;
}

YAML::Node YamlReader::child(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& m = map;
  return m[key];
}

void YamlReader::known(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& keys) const {
  if (!map.IsDefined() || map.IsNull()) return;
  if (!map.IsMap()) fail(map, prefix, "expected a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    if (!keys.count(k)) fail(kv.first, prefix.empty() ? k : prefix + "." + k, "unknown key (known: " + joinComma(keys) + ")");
  }
}

double YamlReader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a number");
  double x = 0;
  try {
    x = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(x)) fail(n, field, "'" + n.Scalar() + "' is not finite");
  return x;
}

double YamlReader::number(const YAML::Node& n, const std::string& field, const Range& range) const {
  const double x = number(n, field);
  try {
    checkRange(range, x, 0, field);
  } catch (const RangeError& e) {
    fail(n, field, std::string(e.what()).substr(field.size() + 2));  // the message after "FIELD: "
  }
  return x;
}

std::string YamlReader::text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a string");
  return n.Scalar();
}

bool YamlReader::flag(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, field, "expected true or false, got '" + n.Scalar() + "'");
  }
}

std::uint64_t YamlReader::seed(const YAML::Node& n, const std::string& field) const {
  std::uint64_t v = 0;
  const std::string t = n.IsScalar() ? n.Scalar() : "";
  if (!parseSeed(t, v)) fail(n, field, "'" + t + "' is not an integer in [0, 18446744073709551615]");
  return v;
}

const Range& YamlReader::rangeOf(const std::string& field) const {
  if (const Range* r = table_ ? findRange(*table_, field) : nullptr) return *r;
  throw std::logic_error("YamlReader: no range for '" + field + "'");
}

namespace {
std::string dotted(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}
bool absent(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }
}  // namespace

double YamlReader::number(const YAML::Node& map, const std::string& prefix, const std::string& key,
                          double def) const {
  const std::string field = dotted(prefix, key);
  const Range& r = rangeOf(field);
  const YAML::Node n = child(map, key);
  return absent(n) ? def : number(n, field, r);
}

int YamlReader::integer(const YAML::Node& map, const std::string& prefix, const std::string& key, int def) const {
  const std::string field = dotted(prefix, key);
  const Range& r = rangeOf(field);
  if (!r.integer || r.lo < -2147483648.0 || r.hi > 2147483647.0)
    throw std::logic_error("YamlReader: '" + field + "' is not an int range");
  const YAML::Node n = child(map, key);
  return absent(n) ? def : static_cast<int>(number(n, field, r));
}

std::uint64_t YamlReader::seed(const YAML::Node& map, const std::string& prefix, const std::string& key,
                               std::uint64_t def) const {
  const std::string field = dotted(prefix, key);
  rangeOf(field);  // documented in the table (the full 64 bits)
  const YAML::Node n = child(map, key);
  return absent(n) ? def : seed(n, field);
}

Eigen::VectorXd YamlReader::vec(const YAML::Node& map, const std::string& prefix, const std::string& key,
                                const Eigen::VectorXd& def) const {
  const std::string field = dotted(prefix, key);
  const Range& r = rangeOf(field);
  const YAML::Node n = child(map, key);
  if (absent(n)) return def;
  if (!n.IsSequence() || static_cast<long>(n.size()) != def.size())
    fail(n, field, "expected a list of " + std::to_string(def.size()) + " numbers");
  Eigen::VectorXd v(def.size());
  for (std::size_t i = 0; i < n.size(); ++i)
    v(static_cast<long>(i)) = number(n[i], field + "[" + std::to_string(i) + "]", r);
  return v;
}

bool YamlReader::flag(const YAML::Node& map, const std::string& prefix, const std::string& key, bool def) const {
  const YAML::Node n = child(map, key);
  return absent(n) ? def : flag(n, dotted(prefix, key));
}

std::string YamlReader::text(const YAML::Node& map, const std::string& prefix, const std::string& key,
                             const std::string& def) const {
  const YAML::Node n = child(map, key);
  return absent(n) ? def : text(n, dotted(prefix, key));
}

}  // namespace fitbench::scenes
