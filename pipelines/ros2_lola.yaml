pipeline: ros2_lola
doc: >
  Lola's obstacle perception (lola.yaml, seed 000 section IV) beside a ROS 2 system, over DDS
  without ROS installed (issue 13). In: sensor_msgs/PointCloud2 on /camera/depth/points (the
  trigger: one frame per cloud, x y z FLOAT32 or FLOAT64 at any offset, frame
  *_optical_frame -> camera; QoS sensor_data, best effort keep last 5, which matches a
  best-effort or a reliable publisher) and geometry_msgs/PoseStamped on /camera/pose (world
  from the camera, frame_id map or odom -> world; QoS reliable, keep last 10), paired by
  exactly equal header.stamp. The robot's feet are cropped as in lola_recording.yaml. Out:
  visualization_msgs/MarkerArray of the real obstacles on /plexus/obstacles (frame map,
  reliable; spheres for point-SSVs, cylinders with end spheres for line-SSVs, DELETE when one dies), the camera
  pose on /tf (map -> camera_depth_optical_frame, stamped with the cloud's stamp) and the
  obstacles as JSON lines (obstacles.jsonl). Domain 0 (ROS_DOMAIN_ID); Cyclone's normal
  configuration (CYCLONEDDS_URI). No cloud for 5 s ends the run. Tests set
  cyclonedds_config loopback and their own domain.
extends: lola.yaml
stages:
  source:                                      # the camera's cloud + its pose
    use: ros2_topic_in
    params:
      topic: /camera/depth/points
      qos: sensor_data                         # best effort: matches any publisher
      pose_topic: /camera/pose
      pose_qos: reliable
      domain: 0
      timeout: 5.0                             # no cloud within it ends the stream
      pair_timeout: 0.5                        # a cloud without its pose by then is dropped
  feet:                                        # the robot's own feet, in front of its toes
    use: crop_box
    inputs: { cloud: world.cloud }
    params: { min: [-1.0, -1.0, -0.5], max: [0.6, 1.0, 0.5], negative: true }
  voxel:
    inputs: { cloud: feet.cloud }
  markers:                                     # for RViz: MarkerArray, fixed frame map
    use: ros2_markers_out
    inputs: { obstacles: tracker.real }
    params: { topic: /plexus/obstacles, qos: reliable, domain: 0, frame_map: ["world:map"] }
  tf:                                          # map -> the camera's optical frame
    use: ros2_tf_out
    inputs: { pose: source.pose }
    params:
      topic: /tf
      qos: reliable
      domain: 0
      frame_map: ["world:map", "camera:camera_depth_optical_frame"]
