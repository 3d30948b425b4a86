pipeline: minimal
threads: 1
frames: 3
on_error: skip_frame
stages:
  source:
    use: synthetic
    params: { frames: 3, seed: 2 }
  world:
    use: to_world
    inputs: { cloud: source.cloud, pose: source.pose }
  voxel:
    use: voxel_grid
    inputs: { cloud: world.cloud, labels: source.labels }
    params: { leaf: 0.05 }
  obstacles:
    use: obstacle_jsonl
    enabled: false
