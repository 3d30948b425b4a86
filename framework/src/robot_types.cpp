// Lookups of the robot port types (plexus/types/robot.hpp).
#include "plexus/types/robot.hpp"

#include <algorithm>

namespace plexus {
namespace {

template <typename T, typename Name>
const T* find_named(const std::vector<T>& items, std::string_view name, Name name_of) {
  const auto it = std::find_if(items.begin(), items.end(),
                               [&](const T& item) { return name_of(item) == name; });
  return it == items.end() ? nullptr : &*it;
}

}  // namespace

std::optional<double> JointState::position(std::string_view name) const {
  for (std::size_t i = 0; i < names.size() && i < positions.size(); ++i)
    if (names[i] == name) return positions[i];
  return std::nullopt;
}

const SkeletonChain* Skeleton::chain(std::string_view name) const {
  return find_named(chains, name, [](const SkeletonChain& c) { return c.name; });
}

std::size_t Skeleton::point_count() const {
  std::size_t n = 0;
  for (const SkeletonChain& c : chains) n += c.points.size();
  return n;
}

const SphereChain* SphereModel::chain(std::string_view name) const {
  return find_named(chains, name, [](const SphereChain& c) { return c.name; });
}

const ArmCollision* CollisionPoints::arm(std::string_view chain) const {
  return find_named(arms, chain, [](const ArmCollision& a) { return a.chain; });
}

namespace robot_category {
const char* name(std::uint32_t category) {
  static const char* const kNames[count] = {"outside",        "robot",    "obstacle_left",
                                            "obstacle_right", "obstacle_both", "operated",
                                            "other"};
  return category < count ? kNames[category] : "unknown";
}
}  // namespace robot_category

}  // namespace plexus
