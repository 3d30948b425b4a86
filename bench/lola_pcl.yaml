# The plain-PCL version of pipelines/lola.yaml for docs/performance.md: pcl::VoxelGrid,
# pcl::SACSegmentation and a kd-tree pcl::EuclideanClusterExtraction, with every parameter
# value of lola.yaml (the voxel stage changes type, so its leaf is restated) and the same SSV
# and tracker stages. Needs --plugin-path build/bench/plugins (bench/compare_lola.sh).
extends: ../pipelines/lola.yaml
pipeline: lola_pcl
stages:
  voxel:
    use: pcl_voxel_grid
    inputs: { cloud: world.cloud }
    params: { leaf: 0.01 }
  segmenter:
    params: { method: pcl }
