pipeline: hubo
doc: >
  Seed 002's search phase for Hubo 2+ on the embedded hubo_ingress scene, standing still at
  the start (no planner yet, no cmd_vel: the sway fades to nothing) 3.4 m before the vehicle's
  passenger-side doorway, which the upper camera sees through the gap between seat and
  dashboard. The two depth clouds are merged into the head frame (z up), the ground is tracked
  by RANSAC, a Kalman filter and a gate (the vehicle floor 0.25 m up is gated, never locked
  onto), the rectified obstacles are trimmed to the vehicle's known footprint and the doorway
  stage finds the floor rectangle behind the doorway with the vehicle's axis known (the seed's
  two free variables) and P_entry; docking gives the robot's error to P_entry in door
  coordinates. The ground frame is the head's, levelled, on the ground under it: with the
  robot standing at the start it is the scene's world frame, so the vehicle's pose from the
  scene's parameters places the axis and the trimming box.
clock: hubo
on_error: skip_frame   # before the ground is acquired, and a frame without a floor, give nothing
stages:
  hubo:
    use: hubo_ingress
    params: { seed: 1 }

  merge:
    use: merge_clouds
    inputs: { cloud_0: hubo.cloud_0, cloud_1: hubo.cloud_1 }
    # hubo_ingress's mounts: 0.03 m above / below the head, 7.5 and 52.5 deg down (the defaults).
    params: { frame: head, mount_0: [0, 0, 0.03, 0, 7.5, 0], mount_1: [0, 0, -0.03, 0, 52.5, 0] }

  ground:
    use: ground_tracker
    inputs: { cloud: merge.cloud }
    params: { range: 3.0, ground_threshold: 0.05, reacquire_after: 15 }

  vehicle:
    use: crop_box
    inputs: { cloud: ground.obstacles }
    # The vehicle's 2.4 x 1.2 m body at (4, 0, -90 deg) and a 0.2 m margin: world x 3.2..4.8,
    # y -1.4..1.4, below the roof.
    params: { min: [3.2, -1.4, 0.0], max: [4.8, 1.4, 1.8] }

  doorway:
    use: doorway
    inputs: { cloud: vehicle.cloud, robot: ground.rectification }
    # The seed's two free variables: the centreline through the vehicle's centre (4, 0) at
    # -90 deg; the floor's offset along it and its length (doorway's min_fill stops it at the
    # seat and dashboard faces, no length bound needed).
    params: { mode: axis_known, axis: [4.0, 0.0, -90.0], vehicle_width: 1.2,
              along_range: [-1.2, 1.2], standoff: 0.25 }

  dock:
    use: docking
    inputs: { pose: ground.rectification, entry: doorway.entry }
