pipeline: x
extends: /dev/zero
stages:
  source:
    use: pcd_sequence
    params: { path: /dev, poses: /dev/zero }
  images:
    use: depth_images
    params: { depth: "/dev/null", poses: /dev/stdin, fx: 1, fy: 1, cx: 0, cy: 0 }
