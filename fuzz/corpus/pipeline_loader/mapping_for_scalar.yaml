pipeline: { name: x }
threads: [1, 2]
frames: { n: 3 }
stages:
  source:
    use: { type: synthetic }
    params: { frames: { a: 1 }, seed: [1] }
  voxel:
    use: voxel_grid
    inputs: [source.cloud]
    params: [leaf, 0.01]
