pipeline: g1
doc: >
  Seed 003's navigation for a Unitree G1 in closed loop, in simulation: the g1_room source
  walks the robot by the previous tick's velocity command (a feedback edge) and gives its
  D435i's cloud, IMU (200 Hz), drifting leg odometry (50 Hz), a late, dropping, jumping visual
  pose (5 Hz) and the truth. An EKF fuses odometry, gyro and visual pose (eqs. 4.1-4.7); the
  camera's pose from the estimate maps the cloud into a 0.05 m occupancy grid inflated 0.5 m;
  A* plans to the current waypoint on it and DWA turns the path into the command. The run ends
  after `duration` of simulated time; navigation_eval scores the EKF, the odometry alone and the
  visual pose alone against the truth, and the waypoints reached.
clock: sim
on_error: skip_frame   # a tick without a plan leaves the robot standing, the loop goes on
stages:
  sim:
    use: g1_room
    params: { seed: 1, duration: 120 }
    inputs: { cmd_vel: dwa.cmd_vel@previous, goal: goals.goal@previous }

  ekf:
    use: pose_ekf
    inputs: { odometry: sim.odometry, imu: sim.imu, visual: sim.visual }

  camera:
    use: camera_pose
    inputs: { pose: ekf.pose }
    params: { position: [0, 0, 1.2], roll_pitch_yaw: [0, 20, 0] }   # g1_room's D435i mount

  world:
    use: to_world
    inputs: { cloud: sim.cloud, pose: camera.pose }

  map:
    use: occupancy_grid
    inputs: { cloud: world.cloud, pose: camera.pose }
    # The room (x -1..7, y -1..5) and a margin, at the seed's 0.05 m and 0.5 m inflation.
    params: { origin_x: -1.5, origin_y: -1.5, width: 180, height: 140,
              floor_band: 0.12, max_range: 3.0, l_max: 2.0 }

  goals:
    use: waypoints
    inputs: { pose: ekf.pose }
    # g1_room's suggested tour: across the room, to the door, through it, down the back room.
    params: { waypoints: [3.0, 1.0, 4.3, 4.0, 6.0, 4.0, 6.0, 0.5], tolerance: 0.3 }

  plan:
    use: astar_grid
    inputs: { grid: map.grid, goal: goals.goal, start: ekf.pose }
    params: { unknown_passable: true }   # the room is unknown until the camera has seen it

  dwa:
    use: dwa
    inputs: { grid: map.grid, path: plan.path, pose: ekf.pose, goal: goals.goal }
    params: { reject_unknown: false }

  score:
    use: navigation_eval
    inputs: { pose: ekf.pose, truth: sim.truth, odometry: sim.odometry, visual: sim.visual,
              goal: goals.goal }

  estimate_out:
    use: trajectory_tum
    inputs: { pose: ekf.pose }
    params: { path: estimate.txt }

  truth_out:
    use: trajectory_tum
    inputs: { poses: sim.truth }
    params: { path: truth.txt }

  commands:
    use: twist_jsonl
    inputs: { twist: dwa.cmd_vel }

  pictures:
    use: grid_png
    inputs: { grid: map.grid, path: plan.path, trajectory: dwa.trajectory, pose: ekf.pose,
              truth: sim.truth, goal: goals.goal }
    params: { path: pictures, every: 75, scale: 4 }
