pipeline: x
stages:
  a:
    use: to_world
    inputs: { cloud: b.cloud, pose: a.pose }
  b:
    use: voxel_grid
    inputs: { cloud: a.cloud, labels: nowhere.labels, nothing: a.cloud }
    params: { leaf: -1, leef: 0.1 }
  c:
    use: crop_box
    inputs: { cloud: a }
    params: { min: [1, 2], max: [a, b, c] }
