pipeline: kinect_oni
doc: >
  A Kinect recording (.oni) played through OpenNI2 once, end to end, through Lola's obstacle
  chain: each depth frame becomes an organized camera-frame cloud (seed 001, eq. 1), goes to
  the world by a fixed camera pose (the recording has none), into 1 cm voxels, planes out and
  clusters, SSVs, the obstacle pool; every frame's cloud is written as PCD and a picture of
  what the pipeline saw goes to pictures/.
stages:
  camera:
    use: openni2
    params: { file: ../../shared/data/kinect_oni/test.oni }
  camera_pose:
    use: static_pose
    params: { position: [0, 0, 1.0], roll_pitch_yaw: [0, 0, 0] }
  cloud:
    use: depth_to_cloud
    inputs: { depth: camera.depth }
  world:
    use: to_world
    inputs: { cloud: cloud.cloud, pose: camera_pose.pose }
  voxel:
    use: voxel_grid
    inputs: { cloud: world.cloud }
    params: { leaf: 0.01 }
  segmenter:                                   # a room: floor and walls are supports
    use: ransac_euclidean
    inputs: { cloud: voxel.cloud }
    params: { max_planes: 4, min_plane_fraction: 0.05, min_points: 300 }
  approximator:
    use: ssv
    inputs: { clusters: segmenter.clusters, pose: camera_pose.pose }
  tracker:
    use: obstacle_pool
    inputs: { obstacles: approximator.obstacles, pose: camera_pose.pose }
  clouds:
    use: cloud_pcd
    inputs: { cloud: cloud.cloud }
    params: { path: clouds }
  pictures:
    use: render_png
    inputs: { obstacles: tracker.real, pose: camera_pose.pose, depth: camera.depth, clusters: segmenter.clusters }
    params: { path: pictures, extent: 5 }
