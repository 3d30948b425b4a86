# Two branches of ransac_euclidean (3 cm and 1 cm clustering tolerance) on the synthetic walk,
# each with its own voxel grid and scored against the ground-truth labels: the test of
# `plexus compare`.
pipeline: compare_two_tolerances
frames: 6
stages:
  source:
    use: synthetic
    params: { frames: 6 }
  world:
    use: to_world
    inputs: { cloud: source.cloud, pose: source.pose }
  voxel_a:
    use: voxel_grid
    inputs: { cloud: world.cloud }
  tol_3cm:
    use: ransac_euclidean
    inputs: { cloud: voxel_a.cloud }
    params: { tolerance: 0.03, axis: [0, 0, 1] }
  eval_3cm:
    use: segmentation_eval
    inputs: { clusters: tol_3cm.clusters, labels: source.labels, voxel_of: voxel_a.voxel_of }
    params: { invalid_labels: [], background_labels: [0], segment_min_label: 1 }
  voxel_b:
    use: voxel_grid
    inputs: { cloud: world.cloud }
  tol_1cm:
    use: ransac_euclidean
    inputs: { cloud: voxel_b.cloud }
    params: { tolerance: 0.01, axis: [0, 0, 1] }
  eval_1cm:
    use: segmentation_eval
    inputs: { clusters: tol_1cm.clusters, labels: source.labels, voxel_of: voxel_b.voxel_of }
    params: { invalid_labels: [], background_labels: [0], segment_min_label: 1 }
