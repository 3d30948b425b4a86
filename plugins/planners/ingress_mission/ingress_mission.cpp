// ingress_mission.cpp — seed 002's search → approach → docking phases (ingress_mission.hpp).
#include "ingress_mission.hpp"

#include <algorithm>
#include <cmath>

namespace plexus::planners {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

bool same_plan(const std::vector<PlanarPose>& a, const std::vector<PlanarPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].yaw != b[i].yaw) return false;
  return true;
}

ModalCommand turn_by(double angle) {
  return {angle > 0.0 ? ModalKind::turn_left : ModalKind::turn_right, std::abs(angle)};
}

}  // namespace

const char* ingress_phase_name(IngressPhase phase) {
  switch (phase) {
    case IngressPhase::search: return "search";
    case IngressPhase::approach: return "approach";
    case IngressPhase::docking: return "docking";
    case IngressPhase::done: return "done";
    case IngressPhase::failed: return "failed";
  }
  return "search";
}

void IngressMission::enter(IngressPhase phase, double stamp) {
  phase_ = phase;
  phase_started_ = stamp;
}

void IngressMission::fail(const std::string& why, double stamp) {
  failure_ = why;
  enter(IngressPhase::failed, stamp);
}

ModalCommand IngressMission::issue(ModalCommand cmd, double stamp) {
  cmd.stamp = stamp;
  issued_at_ = stamp;
  moved_since_ = false;
  ++directives_;
  return cmd;
}

// A directive is over once movement was seen since it was issued and the robot is still
// again, or, for one too small to show, when the robot stayed still for settle_timeout.
bool IngressMission::settled(const MissionStep& in) {
  if (!issued_at_) return in.still;
  if (!in.still) {
    moved_since_ = true;
    return false;
  }
  if (moved_since_ || in.stamp - *issued_at_ >= config_.settle_timeout) {
    issued_at_.reset();
    return true;
  }
  return false;
}

// Seed 002 §IV: the walking controller "cannot turn while walking": face the next subgoal
// (turn in place), then walk straight to it. A subgoal is reached when within
// reach_tolerance or passed along its segment (an open-loop walk lands a few percent long
// or short); the last one is the approach goal, reached within approach_tolerance.
std::optional<ModalCommand> IngressMission::approach_directive(const PlanarPose& robot) {
  while (next_ < targets_.size()) {
    const PlanarPose& t = targets_[next_];
    const PlanarPose& from = next_ == 0 ? plan_.front() : targets_[next_ - 1];
    const double dx = t.x - robot.x, dy = t.y - robot.y;
    const double dist = std::hypot(dx, dy);
    const double sx = t.x - from.x, sy = t.y - from.y;
    const bool passed = (sx * -dx + sy * -dy) > 0.0;
    const bool last = next_ + 1 == targets_.size();
    if (dist < (last ? config_.approach_tolerance : config_.reach_tolerance) || passed) {
      ++next_;
      continue;
    }
    const double err = wrap_angle(std::atan2(dy, dx) - robot.yaw);
    if (std::abs(err) > config_.turn_tolerance) return turn_by(err);
    return ModalCommand{ModalKind::step_forward, dist};
  }
  return std::nullopt;
}

MissionDecision IngressMission::step(const MissionStep& in) {
  MissionDecision out;
  if (!started_) {
    started_ = true;
    phase_started_ = in.stamp;
  }
  const double in_phase = in.stamp - phase_started_;
  const bool ready = settled(in);

  if (phase_ == IngressPhase::search) {
    // Seed 002 §III: P_entry from the standing robot's view, the median of a few sightings.
    if (in.entry) sightings_.push_back(*in.entry);
    if (static_cast<int>(sightings_.size()) >= config_.search_frames) {
      std::vector<double> xs, ys, cs, ss;
      for (const PlanarPose& p : sightings_) {
        xs.push_back(p.x);
        ys.push_back(p.y);
        cs.push_back(std::cos(p.yaw));
        ss.push_back(std::sin(p.yaw));
      }
      const PlanarPose m{median(xs), median(ys), std::atan2(median(ss), median(cs))};
      // Sightings off the median (a wrong rectangle on one frame) are dropped; the search
      // goes on until search_frames agree.
      const auto off = std::remove_if(sightings_.begin(), sightings_.end(), [&](const auto& p) {
        return std::hypot(p.x - m.x, p.y - m.y) > config_.search_spread;
      });
      if (off == sightings_.end()) {
        entry_ = m;
        enter(IngressPhase::approach, in.stamp);
      } else {
        sightings_.erase(off, sightings_.end());
      }
    }
    if (phase_ == IngressPhase::search && in_phase > config_.search_timeout)
      fail("search: no agreed P_entry within " + std::to_string(config_.search_timeout) +
               " s (" + std::to_string(sightings_.size()) + " sightings)",
           in.stamp);
  } else if (phase_ == IngressPhase::approach) {
    if (in.subgoals && !in.subgoals->poses.empty() && !same_plan(in.subgoals->poses, plan_)) {
      // A new plan (the first, or a replan from where the robot was): follow it from its start.
      plan_ = in.subgoals->poses;
      targets_.clear();
      for (std::size_t i = 1; i < plan_.size(); ++i) {
        const PlanarPose& p = plan_[i];
        const PlanarPose& prev = targets_.empty() ? plan_.front() : targets_.back();
        if (std::hypot(p.x - prev.x, p.y - prev.y) > 1e-9) targets_.push_back(p);
      }
      next_ = 0;
    }
    if (plan_.empty() && in_phase > config_.plan_timeout) {
      fail("approach: no path to P_entry within " + std::to_string(config_.plan_timeout) + " s",
           in.stamp);
    } else if (!plan_.empty() && ready && in.robot) {
      if (auto cmd = approach_directive(*in.robot)) {
        if (directives_ >= config_.max_approach_directives)
          fail("approach: " + std::to_string(directives_) + " directives without reaching P_entry",
               in.stamp);
        else
          out.command = issue(*cmd, in.stamp);
      } else {
        const double err = wrap_angle(entry_->yaw - in.robot->yaw);
        if (std::abs(err) > config_.turn_tolerance)
          out.command = issue(turn_by(err), in.stamp);
        else
          enter(IngressPhase::docking, in.stamp);
      }
    }
  } else if (phase_ == IngressPhase::docking) {
    if (ready && in.dock) {
      // Seed 002 §V: the zone is judged on a settled pose only.
      if (in.dock_in_zone) {
        enter(IngressPhase::done, in.stamp);
      } else if (in.dock->kind != ModalKind::stop) {
        out.command = issue(*in.dock, in.stamp);
      }
    }
    if (phase_ == IngressPhase::docking && in_phase > config_.docking_timeout)
      fail("docking: not in the target zone after " + std::to_string(config_.docking_timeout) +
               " s",
           in.stamp);
  }

  if (entry_) {
    // P_entry sits a stand-off from the vehicle, inside the costmap's inflation: the approach
    // walks to a point approach_offset before it, docking's short steps do the rest (§V).
    Goal g;
    g.pose = {entry_->x - config_.approach_offset * std::cos(entry_->yaw),
              entry_->y - config_.approach_offset * std::sin(entry_->yaw), entry_->yaw};
    g.tolerance = config_.approach_tolerance;
    g.all_reached = phase_ == IngressPhase::done;
    g.stamp = in.stamp;
    out.goal = g;
  }
  return out;
}

}  // namespace plexus::planners
