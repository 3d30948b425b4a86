// ingress_mission.hpp — seed 002's phases of vehicle ingress as one state machine: search
// (the doorway's entry pose P_entry, averaged over a few frames while standing), approach
// (walk the planner's subgoals with turn-in-place and walk-straight directives, §IV), docking
// (pass on the docking planner's shortened steps until the target zone, §V), then done — or
// failed, with the reason. Every directive waits until visual odometry reports no movement
// (§V: "we require that visual odometry report no movement before allowing a final
// measurement"), so each decision is made on a settled pose.
//
//   IngressMission mission(IngressMissionConfig{});
//   MissionStep in;  in.stamp = t;  in.robot = pose;  in.still = still.still;
//   in.entry = doorway_entry;  in.subgoals = planner_subgoals;  in.dock = docking_command;
//   const MissionDecision out = mission.step(in);   // out.command to the walking controller
//   if (mission.phase() == IngressPhase::done) ...   // in the target zone
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plexus/types/modal_command.hpp"
#include "plexus/types/navigation.hpp"

namespace plexus::planners {

enum class IngressPhase { search, approach, docking, done, failed };
const char* ingress_phase_name(IngressPhase phase);

struct IngressMissionConfig {
  int search_frames = 10;          // P_entry sightings averaged before walking
  double search_spread = 0.10;     // m: sightings farther than this from their median restart
  double search_timeout = 15.0;    // s without an agreed P_entry: failed
  double reach_tolerance = 0.08;   // m: a subgoal this close (or passed) is reached
  double turn_tolerance = 0.0523598775598299;  // rad (3°): a larger heading error is turned
  double approach_tolerance = 0.15;  // m from the approach goal: docking begins
  double approach_offset = 0.10;   // m: the approach goal is P_entry moved back this far
  double settle_timeout = 1.5;     // s: a directive that showed no movement is over by then
  int max_approach_directives = 80;
  double docking_timeout = 60.0;   // s in docking without reaching the zone: failed
  double plan_timeout = 5.0;       // s in approach without subgoals: failed
};

// What the mission sees on one tick.
struct MissionStep {
  double stamp = 0.0;
  std::optional<PlanarPose> robot;          // the robot in the world (visual odometry)
  bool still = false;                       // visual odometry reports no movement
  std::optional<PlanarPose> entry;          // P_entry seen on this frame
  std::optional<Path> subgoals;             // the approach planner's (previous tick)
  std::optional<ModalCommand> dock;         // the docking planner's next directive
  bool dock_in_zone = false;                // the docking planner's measured zone test
};

struct MissionDecision {
  std::optional<ModalCommand> command;  // a new directive on this tick, else none
  std::optional<Goal> goal;             // the approach goal once P_entry is chosen (all_reached
                                        // when done)
};

class IngressMission {
 public:
  explicit IngressMission(const IngressMissionConfig& config) : config_(config) {}
  MissionDecision step(const MissionStep& in);

  IngressPhase phase() const { return phase_; }
  const std::string& failure() const { return failure_; }  // why, when failed
  const std::optional<PlanarPose>& entry() const { return entry_; }
  int directives() const { return directives_; }
  double phase_started() const { return phase_started_; }

 private:
  void enter(IngressPhase phase, double stamp);
  void fail(const std::string& why, double stamp);
  bool settled(const MissionStep& in);
  std::optional<ModalCommand> approach_directive(const PlanarPose& robot);
  ModalCommand issue(ModalCommand cmd, double stamp);

  IngressMissionConfig config_;
  IngressPhase phase_ = IngressPhase::search;
  std::string failure_;
  double phase_started_ = 0.0;
  bool started_ = false;
  std::vector<PlanarPose> sightings_;
  std::optional<PlanarPose> entry_;
  // The directive in flight: when it was issued and whether movement has been seen since.
  std::optional<double> issued_at_;
  bool moved_since_ = false;
  int directives_ = 0;
  // The followed subgoals: their distinct positions after the start, and the next one.
  std::vector<PlanarPose> targets_;
  std::vector<PlanarPose> plan_;
  std::size_t next_ = 0;
};

}  // namespace plexus::planners
