pipeline: g1_mapping_slambook
doc: >
  g1_mapping.yaml's chain on slambook's 5 Kinect frames of a room (poses camera to world, the
  world being about the first camera's frame, whose y points down): pictures of frames 0, 2
  and the last, 4.
extends: g1_mapping.yaml
stages:
  source:                                     # the TUM source is replaced by `slambook`
    enabled: false
  slambook:
    use: depth_images
    params:
      depth: ../../shared/data/slambook_rgbd/depth/*.pgm
      color: ../../shared/data/slambook_rgbd/color/*.png
      poses: ../../shared/data/slambook_rgbd/pose.txt
      fx: 518.0
      fy: 519.0
      cx: 325.5
      cy: 253.5
  cloud:
    inputs: { depth: slambook.depth }
  world:
    inputs: { pose: slambook.pose }
  map:
    inputs: { pose: slambook.pose }
    # The world's up and floor, from the data (5 frames, every 4th pixel, 49k points in the
    # world by their poses): the largest RANSAC plane (2 cm), 28 % of the points, has normal
    # (-0.0932, -0.9498, -0.2987) — the up the cameras' mean -y suggests, (-0.11, -0.99, -0.01),
    # tilted 17°, as the world is the first camera's frame and that camera looks down — at
    # -1.378 m along it, 1.38 m below the first camera; a second plane of 4.7 % with the same
    # normal within 2.5° lies at -1.426 m (the far floor; Kinect depth bends it). Heights along
    # that normal: 18k points in -1.50..-1.30, under 1k in every 0.1 m bin above up to the
    # camera, none below. So floor_height -1.39 with floor_band 0.06 takes both as floor. The
    # cameras walk from (-0.23, 0.03) to (-1.57, 1.64) in the grid's plane (axes: world x
    # without its up part, then up x that); the grid spans 10 x 10 m around them.
    params: { origin_x: -6.0, origin_y: -4.2, width: 200, height: 200,
              up: [-0.093199, -0.949787, -0.298696], floor_height: -1.39 }
  camera_path:
    inputs: { pose: slambook.pose }
  pictures:
    params: { every: 2 }
