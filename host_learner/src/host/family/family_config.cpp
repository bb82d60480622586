#include "mtrf/host/family/family_config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {

struct FamilyConfig::Impl {
  YAML::Node root;
};

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(key);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// The node at a dotted key, or an undefined/null node when a part is missing.
YAML::Node lookup(const YAML::Node& root, const std::string& key) {
  // reset() rebinds the handle; operator= on a yaml-cpp node would assign into the document.
  YAML::Node current;
  current.reset(root);
  if (key.empty()) return current;
  for (const std::string& part : split_key(key)) {
    if (!current.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& parent = current;
    const YAML::Node next = parent[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    current.reset(next);
  }
  return current;
}

std::string line_suffix(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  const int line = node.Mark().line;
  return line >= 0 ? " (line " + std::to_string(line + 1) + ")" : "";
}

bool scalar_number(const YAML::Node& node, double& out) {
  if (!node.IsScalar() || node.Tag() == "!") return false;
  return YAML::convert<double>::decode(node, out) && std::isfinite(out);
}

// The node as the user wrote it: numbers bare, strings quoted, sequences in flow style.
std::string value_text(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Map: return "<map>";
    case YAML::NodeType::Undefined: return "<missing>";
    case YAML::NodeType::Sequence: {
      std::string out = "[";
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (i > 0) out += ", ";
        out += value_text(node[i]);
      }
      return out + "]";
    }
    case YAML::NodeType::Scalar: {
      double unused = 0;
      if (node.Tag() != "!" && YAML::convert<double>::decode(node, unused)) return node.Scalar();
      return "'" + node.Scalar() + "'";
    }
  }
  return "<unknown>";
}

std::string range_text(double lo, double hi) {
  return "must be in [" + json_number(lo) + ", " + json_number(hi) + "]";
}

}  // namespace

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[40];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

FamilyConfig::FamilyConfig(std::unique_ptr<Impl> impl, std::string source)
    : impl_(std::move(impl)), source_(std::move(source)) {}

FamilyConfig::~FamilyConfig() = default;
FamilyConfig::FamilyConfig(FamilyConfig&&) noexcept = default;
FamilyConfig& FamilyConfig::operator=(FamilyConfig&&) noexcept = default;

FamilyConfig::FamilyConfig(const std::string& path)
    : impl_(std::make_unique<Impl>()), source_(path) {
  std::ifstream in(path);
  if (!in) {
    throw FamilyError(path + ": cannot open the family file (check --config-dir)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  *this = from_string(text.str(), path);
}

FamilyConfig FamilyConfig::from_string(const std::string& text, const std::string& source_name) {
  auto impl = std::make_unique<Impl>();
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FamilyError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!impl->root.IsMap()) {
    throw FamilyError(source_name + ": expected a map of keys at the top level");
  }
  return FamilyConfig(std::move(impl), source_name);
}

void FamilyConfig::record(const std::string& key, std::string json) {
  for (auto& [k, v] : read_) {
    if (k == key) {
      v = std::move(json);
      return;
    }
  }
  read_.emplace_back(key, std::move(json));
}

void FamilyConfig::fail(const std::string& key, const std::string& value, const std::string& rule) {
  const YAML::Node node = lookup(impl_->root, key);
  errors_.push_back(source_ + ": " + key + " = " + value + ": " + rule + line_suffix(node));
}

bool FamilyConfig::has(const std::string& key) const {
  const YAML::Node node = lookup(impl_->root, key);
  return node.IsDefined() && !node.IsNull();
}

double FamilyConfig::number(const std::string& key, double lo, double hi) {
  const YAML::Node node = lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (a number in [" + json_number(lo) +
                      ", " + json_number(hi) + "])");
    return lo;
  }
  double value = 0;
  if (!scalar_number(node, value)) {
    fail(key, value_text(node), "expected a finite number");
    return lo;
  }
  if (value < lo || value > hi) {
    fail(key, value_text(node), range_text(lo, hi));
    return lo;
  }
  record(key, json_number(value));
  return value;
}

long FamilyConfig::integer(const std::string& key, long lo, long hi) {
  const YAML::Node node = lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (an integer)");
    return lo;
  }
  long value = 0;
  if (!node.IsScalar() || !YAML::convert<long>::decode(node, value)) {
    fail(key, value_text(node), "expected an integer");
    return lo;
  }
  if (value < lo || value > hi) {
    fail(key, value_text(node), range_text(static_cast<double>(lo), static_cast<double>(hi)));
    return lo;
  }
  record(key, std::to_string(value));
  return value;
}

std::vector<double> FamilyConfig::numbers(const std::string& key, std::size_t n) {
  return numbers(key, n, -HUGE_VAL, HUGE_VAL);
}

std::vector<double> FamilyConfig::numbers(const std::string& key, std::size_t n, double lo,
                                          double hi) {
  std::vector<double> out(n, std::isfinite(lo) ? lo : 0.0);
  const YAML::Node node = lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (a sequence of " + std::to_string(n) +
                      " numbers)");
    return out;
  }
  if (!node.IsSequence() || node.size() != n) {
    fail(key, value_text(node), "expected a sequence of exactly " + std::to_string(n) + " numbers");
    return out;
  }
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!scalar_number(node[i], values[i])) {
      fail(key + "[" + std::to_string(i) + "]", value_text(node[i]), "expected a finite number");
      return out;
    }
    if (values[i] < lo || values[i] > hi) {
      fail(key + "[" + std::to_string(i) + "]", value_text(node[i]), range_text(lo, hi));
      return out;
    }
  }
  std::string json = "[";
  for (std::size_t i = 0; i < n; ++i) json += (i > 0 ? ", " : "") + json_number(values[i]);
  record(key, json + "]");
  return values;
}

std::array<double, 2> FamilyConfig::interval(const std::string& key, double lo, double hi) {
  const std::size_t errors_before = errors_.size();
  const std::vector<double> v = numbers(key, 2, lo, hi);
  if (errors_.size() == errors_before && !(v[0] < v[1])) {
    // Appended piece by piece: "[" + std::string trips g++ 12's -Wrestrict false positive.
    std::string value = "[";
    value.append(json_number(v[0])).append(", ").append(json_number(v[1])).append("]");
    fail(key, value, "must be [min, max] with min < max");
  }
  return {v[0], v[1]};
}

std::string FamilyConfig::text(const std::string& key) {
  const YAML::Node node = lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (a string)");
    return "";
  }
  if (!node.IsScalar() || node.Scalar().empty()) {
    fail(key, value_text(node), "expected a non-empty string");
    return "";
  }
  record(key, json_string(node.Scalar()));
  return node.Scalar();
}

std::vector<std::string> FamilyConfig::texts(const std::string& key) {
  const YAML::Node node = lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (a sequence of strings)");
    return {};
  }
  if (!node.IsSequence()) {
    fail(key, value_text(node), "expected a sequence of strings");
    return {};
  }
  std::vector<std::string> out;
  std::string json = "[";
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar() || node[i].Scalar().empty()) {
      fail(key + "[" + std::to_string(i) + "]", value_text(node[i]), "expected a non-empty string");
      return {};
    }
    out.push_back(node[i].Scalar());
    json += (i > 0 ? ", " : "") + json_string(out.back());
  }
  record(key, json + "]");
  return out;
}

std::vector<std::string> FamilyConfig::keys(const std::string& key) {
  const YAML::Node node = key.empty() ? impl_->root : lookup(impl_->root, key);
  if (!node.IsDefined()) {
    errors_.push_back(source_ + ": " + key + ": missing key (a map)");
    return {};
  }
  if (!node.IsMap()) {
    fail(key, value_text(node), "expected a map");
    return {};
  }
  std::vector<std::string> out;
  for (const auto& entry : node) out.push_back(entry.first.as<std::string>());
  return out;
}

void FamilyConfig::check_keys(const std::string& key, const std::vector<std::string>& known) {
  const YAML::Node node = key.empty() ? impl_->root : lookup(impl_->root, key);
  if (!node.IsDefined() || !node.IsMap()) return;
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    const std::string path = key.empty() ? name : key + "." + name;
    errors_.push_back(source_ + ": " + path + ": unknown key (known: " + list + ")" +
                      line_suffix(entry.first));
  }
}

void FamilyConfig::finish() const {
  if (errors_.empty()) return;
  std::string what;
  for (const std::string& e : errors_) what += (what.empty() ? "" : "\n") + e;
  throw FamilyError(what);
}

namespace {

// A tree of the recorded keys, emitted in first-read order.
struct JsonTree {
  std::string leaf;  // JSON value when a leaf
  std::vector<std::pair<std::string, JsonTree>> children;

  JsonTree& child(const std::string& name) {
    for (auto& [k, v] : children) {
      if (k == name) return v;
    }
    children.emplace_back(name, JsonTree{});
    return children.back().second;
  }
  std::string str() const {
    if (children.empty()) return leaf.empty() ? "{}" : leaf;
    std::string out = "{";
    for (std::size_t i = 0; i < children.size(); ++i) {
      if (i > 0) out += ", ";
      out += json_string(children[i].first) + ": " + children[i].second.str();
    }
    return out + "}";
  }
};

}  // namespace

std::string FamilyConfig::constants_json() const {
  JsonTree root;
  for (const auto& [key, json] : read_) {
    JsonTree* node = &root;
    for (const std::string& part : split_key(key)) node = &node->child(part);
    node->leaf = json;
  }
  return root.str();
}

}  // namespace mtrf::host
