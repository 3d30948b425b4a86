pipeline: synthetic_walk
doc: >
  The pre-processing of Lola's vision system (seed 000, IV-A) on the embedded synthetic walk:
  the depth camera 1.75 m up, pitched down, walking forward at 0.4 m/s past boxes, cylinders
  and spheres while one object crosses its path. Camera points go to the world frame, into
  1 cm voxels, and everything below 2 cm (the floor) is cropped away.
stages:
  source:
    use: synthetic
    params: { preset: lola_walk, frames: 150, seed: 1 }
    # outputs: cloud (camera frame), pose (world from camera), labels, objects
  world:
    use: to_world
    inputs: { cloud: source.cloud, pose: source.pose }
  voxel:
    use: voxel_grid
    inputs: { cloud: world.cloud, labels: source.labels }
    params: { leaf: 0.01 }
  above_floor:
    use: crop_box
    inputs: { cloud: voxel.cloud, labels: voxel.labels }
    params: { min: [-10, -10, 0.02], max: [20, 10, 3] }
