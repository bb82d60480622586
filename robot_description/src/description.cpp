#include "mtrf/robot_description/description.hpp"

#include <filesystem>

namespace mtrf::robot {

namespace {

std::vector<int> joints_of_kind(const std::vector<Joint>& joints, JointKind kind) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(joints.size()); ++i) {
    if (joints[static_cast<std::size_t>(i)].kind == kind) out.push_back(i);
  }
  return out;
}

template <typename T>
std::optional<int> index_by_name(const std::vector<T>& items, std::string_view name) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

}  // namespace

std::vector<int> Description::arm_joints() const {
  return joints_of_kind(joints, JointKind::arm);
}

std::vector<int> Description::hand_joints() const {
  return joints_of_kind(joints, JointKind::hand);
}

std::optional<int> Description::joint_index(std::string_view joint_name) const {
  return index_by_name(joints, joint_name);
}

std::optional<int> Description::bus_index(std::string_view bus_name) const {
  return index_by_name(buses, bus_name);
}

std::optional<int> Description::action_group_index(std::string_view group_name) const {
  return index_by_name(action_groups, group_name);
}

std::vector<int> Description::joints_on_bus(int bus) const {
  std::vector<int> out;
  for (int i = 0; i < n_joints(); ++i) {
    if (joints[static_cast<std::size_t>(i)].bus_index == bus) out.push_back(i);
  }
  return out;
}

std::uint64_t fnv1a64(std::string_view text) {
  // FNV-1a, 64-bit parameters (Fowler, Noll, Vo; IETF draft-eastlake-fnv).
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t Description::joint_names_hash() const {
  std::string joined;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (i > 0) joined += '\n';
    joined += joints[i].name;
  }
  return fnv1a64(joined);
}

std::string Description::resolve_path(const std::string& path) const {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  fs::path base = fs::path(source_path).parent_path();
  // Shipped descriptions live in <root>/config/robots/ and name files relative to <root>.
  if (base.filename() == "robots" && base.parent_path().filename() == "config") {
    base = base.parent_path().parent_path();
  }
  return (base / p).lexically_normal().string();
}

std::string_view to_string(BusProtocol protocol) {
  return protocol == BusProtocol::can_fd ? "can_fd" : "classic";
}

std::string_view to_string(JointKind kind) {
  return kind == JointKind::arm ? "arm" : "hand";
}

}  // namespace mtrf::robot
