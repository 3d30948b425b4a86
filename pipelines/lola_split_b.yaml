pipeline: lola_split_b
doc: >
  The second half of Lola's recording pipeline (lola_recording.yaml, seed 000 sections IV-B..F)
  in its own process (issue 13, split across processes): ros2_topic_in takes the voxel cloud
  (sensor_msgs/PointCloud2 on /plexus/lola/voxels, the trigger) and the camera pose
  (geometry_msgs/PoseStamped on /plexus/lola/pose) that lola_split_a.yaml publishes, paired by
  exactly equal header.stamp, then the same segmenter, ssv and obstacle_pool as
  lola_recording.yaml, and the real obstacles as JSON lines (obstacles.jsonl). QoS
  reliable_keep_all on both topics, as the publisher's. It stops after lola_recording.yaml's 30
  frames, or when no cloud arrived for 10 s (so start it first, or at most 10 s after A).
  Domain 0 (ROS_DOMAIN_ID), Cyclone's normal configuration (CYCLONEDDS_URI); tests set
  cyclonedds_config loopback and their own domain.
extends: lola_recording.yaml
stages:
  source:                                      # what lola_split_a.yaml publishes
    use: ros2_topic_in
    params:
      topic: /plexus/lola/voxels
      qos: reliable_keep_all
      pose_topic: /plexus/lola/pose
      pose_qos: reliable_keep_all
      domain: 0
      timeout: 10.0                            # no cloud within it ends the stream
      pair_timeout: 2.0                        # nothing is lost: the pose is only late
  world: { enabled: false }                    # these ran in lola_split_a.yaml
  feet: { enabled: false }
  voxel: { enabled: false }
  pictures: { enabled: false }
  segmenter:
    inputs: { cloud: source.cloud }
