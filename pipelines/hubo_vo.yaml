pipeline: hubo_vo
doc: >
  Seed 002's visual odometry (§IV, the approach phase) alone, on real RGB-D frames: the 40
  frames of TUM's freiburg1_rpy (a hand-held Kinect turning on the spot in an office,
  motion-capture truth) feed two branches, plexus's visual_odometry and the anchor, OpenCV's
  own cv::rgbd::RgbdOdometry, each scored by trajectory_error against the ground truth
  (groundtruth.txt at 100 Hz, interpolated at the frames' stamps) by the relative pose error
  per frame. `plexus run --stats` reports both (stages vo_score and anchor_score).
clock: source
stages:
  source:
    use: depth_images
    params: { layout: tum, path: ../../shared/data/tum_fr1_rpy,
              fx: 517.3, fy: 516.5, cx: 318.6, cy: 255.3 }   # fr1's intrinsics (data/README.md)
  truth:
    use: pose_stream
    params: { path: ../../shared/data/tum_fr1_rpy/groundtruth.txt, frame_id: world,
              child_frame_id: camera }
  vo:
    use: visual_odometry
    inputs: { color: source.color, depth: source.depth }
  anchor:
    use: rgbd_odometry
    inputs: { color: source.color, depth: source.depth }
  vo_score:
    use: trajectory_error
    inputs: { pose: vo.pose, truth: truth.poses }
  anchor_score:
    use: trajectory_error
    inputs: { pose: anchor.pose, truth: truth.poses }
