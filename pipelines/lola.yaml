pipeline: lola
doc: >
  Lola's obstacle perception (seed 000, section IV): the head camera's cloud goes to the world
  frame by the kinematic pose, into 1 cm voxels; supporting planes are removed with RANSAC and
  the rest clustered; each cluster is identified, split and fitted with point- and line-SSVs;
  an obstacle pool keeps phantom and real objects across frames; the real set goes to a
  JSON-lines file and, every 3 frames, over UDP to the walking controller. By default it runs
  on the embedded synthetic walk (camera 1.75 m up, walking at 0.4 m/s, one object crossing
  at 0.3 m/s).
stages:
  source:
    use: synthetic
    params: { preset: lola_walk, frames: 300, seed: 1 }
  world:                                       # IV-A: camera -> world by the kinematics
    use: to_world
    inputs: { cloud: source.cloud, pose: source.pose }
  voxel:                                       # IV-A: a homogeneous 1 cm cloud
    use: voxel_grid
    inputs: { cloud: world.cloud }
    params: { leaf: 0.01 }
  segmenter:                                   # IV-B: planes out, Euclidean clusters
    use: ransac_euclidean
    inputs: { cloud: voxel.cloud }
    params: { distance_threshold: 0.02, tolerance: 0.03, axis: [0, 0, 1] }   # horizontal supports
  approximator:                                # IV-C..E, Table II
    use: ssv
    inputs: { clusters: segmenter.clusters, pose: source.pose }
    params: { d_min: 1.5, v_min: 0.003, n_steps: 2, split_axis: mid }
  tracker:                                     # IV-F, Table II
    use: obstacle_pool
    inputs: { obstacles: approximator.obstacles, pose: source.pose }
    params: { noc_real: 5, noc_die: 10, eps_max: 0.05, rho: 0.5, freeze_distance: 1.0 }
  obstacles:
    use: obstacle_jsonl
    inputs: { obstacles: tracker.real }
    params: { path: obstacles.jsonl }
  udp:                                         # IV-F: the real set every 3 cycles
    use: udp_obstacles
    enabled: false
    inputs: { obstacles: tracker.real }
    params: { host: 127.0.0.1, port: 53421, every: 3 }
