pipeline: baxter_compare
doc: >
  Seed 001's Table 1 as three branches on the same frames of the embedded baxter_scene: the
  proposed method of baxter.yaml (superpixels, self-identification, a learnt sphere model), the
  previous method of the seed's section 5 (every ROI point within a fixed radius of the skeleton
  is robot, the rest obstacle) with the same 0.4 m ROI, and the previous method with twice the
  ROI. The fixed radius is the seed's rule: the smallest for which no ground-truth robot point
  of the ROI that could be an obstacle lies outside it (tests/pipelines/baxter_pipeline_test.cpp
  recomputes it from the scene). Each branch's collision points are scored by its own
  self_identification_eval after a one second warm-up. Run it with
  `plexus compare pipelines/baxter_compare.yaml --out DIR` (docs/baxter.md).
extends: baxter.yaml
stages:
  collisions_out: { enabled: false }
  pictures: { enabled: false }

  eval_proposed:
    use: self_identification_eval
    inputs: { categories: selfid.categories, index_map: roi.index_map,
              truth_labels: scene.truth_labels, collisions: collision.collisions,
              truth: scene.truth }

  # The previous method with the same ROI: no superpixels, no learnt model.
  previous:
    use: fixed_radius_robot
    inputs: { cloud: roi.cloud, distance: roi.distance, skeleton: fk.skeleton }
    params: { radius: &radius 0.170 }
  spheres_previous:
    use: fixed_spheres                  # its robot is the neighbourhood of that radius
    inputs: { skeleton: fk.skeleton }
    params: { radius: *radius }
  collision_previous:
    use: collision_predictor
    inputs: { cloud: roi.cloud, categories: previous.categories, spheres: spheres_previous.spheres }
  eval_previous:
    use: self_identification_eval
    inputs: { categories: previous.categories, index_map: roi.index_map,
              truth_labels: scene.truth_labels, collisions: collision_previous.collisions,
              truth: scene.truth }

  # The previous method with twice the ROI: every ROI point outside the radius is an obstacle.
  roi_large:
    use: skeleton_roi
    inputs: { cloud: scene.cloud, skeleton: fk.skeleton }
    params: { r_roi: 0.8 }
  previous_large:
    use: fixed_radius_robot
    inputs: { cloud: roi_large.cloud, distance: roi_large.distance, skeleton: fk.skeleton }
    params: { radius: *radius, d_obs: 0.8 }
  spheres_previous_large:
    use: fixed_spheres
    inputs: { skeleton: fk.skeleton }
    params: { radius: *radius }
  collision_previous_large:
    use: collision_predictor
    inputs: { cloud: roi_large.cloud, categories: previous_large.categories,
              spheres: spheres_previous_large.spheres }
  eval_previous_large:
    use: self_identification_eval
    inputs: { categories: previous_large.categories, index_map: roi_large.index_map,
              truth_labels: scene.truth_labels, collisions: collision_previous_large.collisions,
              truth: scene.truth }
