pipeline: hubo
doc: >
  Seed 002's ingress for Hubo 2+ on the embedded hubo_ingress scene, in closed loop: search,
  approach, docking. The two depth clouds are merged into the head frame, the ground is
  tracked (RANSAC, a Kalman filter, a band around the prediction and a gate: never the
  vehicle floor) and removed; visual odometry on the lower camera's colour and depth gives the
  head's pose in the world (the ground at the robot's start), whose planar part places the
  rectified obstacles in the world. The vehicle is found by template matching on the obstacle
  heightmap, its points feed the doorway search (the floor rectangle between seat and
  dashboard, the vehicle's axis from the detection) whose P_entry the mission averages while
  standing; the obstacles build an occupancy grid and costmap, on which the heading-lattice A*
  plans straight segments and turns in place to P_entry; the mission walks them with modal
  directives, then passes on the docking planner's 2.5 cm steps until the target zone
  (0.1 m x 0.1 m x 5 deg), each directive after visual odometry reports no movement. The run
  ends the tick after the mission is done, or after `duration` with the failure stated in
  mission's `outcome`. hubo_ingress's in_zone, dx, dy, dtheta_deg are the truth.
clock: hubo
on_error: skip_frame   # before the ground is acquired, and a frame without a vehicle or floor
stages:
  hubo:
    use: hubo_ingress
    inputs: { command: mission.command@previous, goal: mission.goal@previous }
    params: { seed: 1, duration: 90 }

  merge:
    use: merge_clouds
    inputs: { cloud_0: hubo.cloud_0, cloud_1: hubo.cloud_1 }
    # hubo_ingress's mounts: 0.03 m above / below the head, 7.5 and 52.5 deg down (the defaults).
    params: { frame: head, mount_0: [0, 0, 0.03, 0, 7.5, 0], mount_1: [0, 0, -0.03, 0, 52.5, 0] }

  ground:
    use: ground_tracker
    inputs: { cloud: merge.cloud }
    params: { range: 3.0, ground_threshold: 0.05, reacquire_after: 15 }

  vo:
    use: visual_odometry
    inputs: { color: hubo.color_1, depth: hubo.depth_1 }
    # The lower camera sees the textured ground near the feet (drift 0.2-0.4 % of the distance
    # walked against 1-1.6 % for the upper one); the output is the head's pose, the head at the
    # start 1.2 m above the world's origin.
    params: { mount: [0, 0, -0.03, 0, 52.5, 0], body_frame: head, frame: world,
              initial_pose: [0, 0, 1.2, 0, 0, 0, 1] }

  still:
    use: no_movement
    inputs: { pose: vo.pose }
    params: { frames: 8, translation: 0.005, rotation: 0.005 }

  robot:
    use: planar_pose
    inputs: { pose: vo.pose }
    params: { sensor_frame: ground }   # ground_tracker's ground frame: the head levelled

  obstacles:
    use: to_world
    inputs: { cloud: ground.obstacles, pose: robot.pose }

  ground_world:
    use: to_world
    inputs: { cloud: ground.cloud, pose: robot.pose }

  vehicle:
    use: vehicle_detector
    inputs: { cloud: obstacles.cloud, ground_cloud: ground_world.cloud, robot: robot.pose }
    # The vehicle does not move: the median of the last 30 detections whose near side was
    # refined (a fraction of a degree from afar; at P_entry only the doorway is in view and the
    # template alone can be degrees off), also on frames that do not see it.
    params: { hold: 30 }

  doorway:
    use: doorway
    inputs: { cloud: vehicle.vehicle_cloud, robot: robot.pose, vehicle: vehicle.vehicle }
    # The seed's two free variables along the detected vehicle's axis: the floor's offset and
    # length (min_fill stops it at the seat and dashboard faces).
    params: { mode: axis_known, vehicle_width: 1.2, along_range: [-1.2, 1.2], standoff: 0.25 }

  map:
    use: occupancy_grid
    inputs: { cloud: obstacles.cloud, pose: robot.pose }
    # 7 x 6 m around the start and the vehicle; Hubo's radius 0.2 m is the inscribed radius,
    # so P_entry 0.25 m before the vehicle's side stays passable.
    params: { resolution: 0.05, origin_x: -1.0, origin_y: -3.0, width: 140, height: 120,
              max_height: 1.4, inscribed_radius: 0.2, inflation_radius: 0.45 }

  mission:
    use: ingress_mission
    inputs: { pose: robot.pose, still: still.no_movement, entry: doorway.entry,
              subgoals: approach.subgoals@previous, dock: dock.command, dock_state: dock.state }

  approach:
    use: astar_grid
    inputs: { grid: map.grid, goal: mission.goal, start: robot.pose }
    # Unknown cells passable (Nav2's allow_unknown): from the start, the cells behind the boxes
    # are unseen, and a vehicle turned 10 deg leaves no path through seen cells (a held-out
    # seed failed "no path"); the plan is redone when the growing map blocks it.
    params: { motion_model: heading_lattice, turn_cost: 0.3, cost_weight: 1.0,
              unknown_passable: true }

  dock:
    use: docking
    inputs: { pose: robot.pose, entry: doorway.entry }
    # Aims at a zone tighter than seed 002's 0.1 m x 0.1 m x 5 deg (hubo_ingress's in_zone, the
    # truth): the measured error is the doorway's and the odometry's, a few cm and a degree.
    params: { zone_x: 0.03, zone_y: 0.03, zone_theta_deg: 1.5 }

  picture:
    use: heightmap_png
    inputs: { cloud: obstacles.cloud, floor: doorway.floor, impingements: doorway.impingements,
              entry: mission.goal, path: approach.path, subgoals: approach.subgoals,
              robot: robot.pose, grid: map.grid }
    params: { every: 30, region: [-1.0, -3.0, 6.0, 3.0] }
