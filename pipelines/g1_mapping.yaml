pipeline: g1_mapping
doc: >
  Seed 003's mapping (§4.2.1) on real RGB-D frames with ground-truth poses: the 40 frames of
  TUM's freiburg1_rpy (a hand-held Kinect turning on the spot in an office, its poses from
  motion capture) are back-projected, moved into the world by their poses and cast into a
  0.05 m occupancy grid (§5.2) inflated 0.5 m; a picture every 13 frames (0, 13, 26 and the
  last, 39), the camera's path as a TUM file, and the map saved at the end in map_server's
  format (map.yaml + map.pgm). g1_mapping_slambook.yaml runs the same chain on slambook's room.
stages:
  source:
    use: depth_images
    params: { layout: tum, path: ../../shared/data/tum_fr1_rpy,
              fx: 517.3, fy: 516.5, cx: 318.6, cy: 255.3 }   # fr1's intrinsics (data/README.md)
  cloud:
    use: depth_to_cloud
    inputs: { depth: source.depth }
    params: { max_depth: 4.0 }                # the Kinect's depth is poor beyond ~4 m
  world:
    use: to_world
    inputs: { cloud: cloud.cloud, pose: source.pose }
  map:
    use: occupancy_grid
    inputs: { cloud: world.cloud, pose: source.pose }
    # The mocap world's up and floor, from the data (all 40 frames, every 4th pixel, 607k
    # points in the world by their poses): RANSAC planes (2 cm) give a desk top of 35 % of the
    # points, normal (0.079, -0.032, 0.996) at 0.82 m, and the floor, 7.8 %, normal
    # (0.0595, -0.0284, 0.9978) at 0.075 m along it, 1.47-1.58 m below the camera; the desk is
    # 0.74 m above the floor. Independently, the Kinect's accelerometer (axes x and y flipped
    # against the optical frame) turned into the world by the mocap rotation, 138 samples over
    # the whole sequence, gives up (0.048, -0.044, 0.998), within 1.1° of the floor's normal
    # (median spread 2.4°). So up is the floor's normal, about 4° off the mocap z, and
    # floor_height 0.075 m. The camera stays at x 1.30, y 0.61: the grid spans 9 x 9 m around it.
    params: { origin_x: -3.2, origin_y: -3.9, width: 180, height: 180,
              up: [0.059501, -0.028401, 0.997824], floor_height: 0.075, floor_band: 0.06 }
  camera_path:
    use: trajectory_tum
    inputs: { pose: source.pose }
    params: { path: camera.txt }
  pictures:
    use: grid_png
    inputs: { grid: map.grid }   # no pose: grid_png draws it in world x, y, not the grid plane
    params: { path: pictures, every: 13, scale: 4 }
