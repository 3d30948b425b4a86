# pipelines/ab_segmenters.yaml plus the plain-PCL reference of docs/segmenters.md:
# SACSegmentation (1 cm) + kd-tree EuclideanClusterExtraction (1 cm, 100 points) on the
# original points.
extends: ../pipelines/ab_segmenters.yaml
pipeline: ab_segmenters_pcl
stages:
  plain_pcl:
    use: ransac_euclidean
    inputs: { cloud: source.cloud }
    params: { method: pcl, distance_threshold: 0.01, tolerance: 0.01, min_points: 100, max_planes: 1, max_points: 1000000 }
  eval_plain_pcl:
    use: segmentation_eval
    inputs: { clusters: plain_pcl.clusters, labels: source.labels }
    params: { invalid_labels: [0], background_labels: [1, 2, 3, 4, 5, 6, 7, 8, 9], segment_min_label: 20 }
