pipeline: lola_split_a
doc: >
  The first half of Lola's recording pipeline (lola_recording.yaml, seed 000 section IV-A) in
  its own process (issue 13, split across processes): the recorded frames -> to_world -> the
  feet crop -> 1 cm voxels, then the voxel cloud published as sensor_msgs/PointCloud2 on
  /plexus/lola/voxels (frame world, x y z FLOAT32) and the camera pose as
  geometry_msgs/PoseStamped on /plexus/lola/pose, both stamped with the frame's stamp. QoS
  reliable_keep_all on both (nothing dropped: the writer blocks while the subscriber is
  behind), each sink waits for its subscriber to match before its first write (at most 30 s)
  and, at the end, until everything was acknowledged. lola_split_b.yaml is the other half;
  start it first or within 30 s. Domain 0 (ROS_DOMAIN_ID), Cyclone's normal configuration
  (CYCLONEDDS_URI); tests set cyclonedds_config loopback and their own domain.
extends: lola_recording.yaml
stages:
  segmenter: { enabled: false }                # these run in lola_split_b.yaml
  approximator: { enabled: false }
  tracker: { enabled: false }
  obstacles: { enabled: false }
  pictures: { enabled: false }
  cloud_out:                                   # the voxel cloud, world frame
    use: ros2_cloud_out
    inputs: { cloud: voxel.cloud }
    params:
      topic: /plexus/lola/voxels
      qos: reliable_keep_all
      domain: 0
      wait_for_subscribers: 1
      subscriber_timeout: 30.0
  pose_out:                                    # world from camera, the cloud's stamp
    use: ros2_pose_out
    inputs: { pose: source.pose }
    params:
      topic: /plexus/lola/pose
      qos: reliable_keep_all
      domain: 0
      wait_for_subscribers: 1
      subscriber_timeout: 30.0
