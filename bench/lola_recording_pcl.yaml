# The plain-PCL version of pipelines/lola_recording.yaml (see lola_pcl.yaml).
extends: ../pipelines/lola_recording.yaml
pipeline: lola_recording_pcl
stages:
  voxel:
    use: pcl_voxel_grid
    inputs: { cloud: feet.cloud }
    params: { leaf: 0.01 }
  segmenter:
    params: { method: pcl }
