pipeline: ab_segmenters_synthetic
doc: >
  The segmenters of ab_segmenters.yaml side by side on the synthetic walk, where the ground
  truth is exact: label 0 is the floor (background), label k is object k. Every branch reads
  the camera-frame cloud (organized) of the same frames. Run it with
  `plexus compare pipelines/ab_segmenters_synthetic.yaml --out DIR`.
frames: 60
stages:
  source:
    use: synthetic
    params: { preset: lola_walk, frames: 60, seed: 1 }

  voxel_ransac:
    use: voxel_grid
    inputs: { cloud: source.cloud }
    params: { leaf: 0.01 }
  ransac:
    use: ransac_euclidean
    inputs: { cloud: voxel_ransac.cloud }
    params: { distance_threshold: 0.02, tolerance: 0.03 }
  eval_ransac:
    use: segmentation_eval
    inputs: { clusters: ransac.clusters, labels: source.labels, voxel_of: voxel_ransac.voxel_of }
    params: &synthetic { invalid_labels: [], background_labels: [0], segment_min_label: 1 }

  global_plane:
    use: global_plane
    inputs: { cloud: source.cloud }
    params: { distance_threshold: 0.02, tolerance: 0.03 }
  eval_global_plane:
    use: segmentation_eval
    inputs: { clusters: global_plane.clusters, labels: source.labels }
    params: *synthetic

  depth_map:
    use: depth_map
    inputs: { cloud: source.cloud }
  eval_depth_map:
    use: segmentation_eval
    inputs: { clusters: depth_map.clusters, labels: source.labels }
    params: *synthetic

  normal_region:
    use: normal_region
    inputs: { cloud: source.cloud }
  eval_normal_region:
    use: segmentation_eval
    inputs: { clusters: normal_region.clusters, labels: source.labels }
    params: *synthetic
