extends: lola.yaml
pipeline: lola_coarse
stages:
  voxel:
    params: { leaf: 0.03 }
  tracker:
    enabled: false
  obstacles:
    enabled: false
