pipeline: baxter
doc: >
  Seed 001's perception for a dual-arm Baxter watched by an eye-to-hand Kinect: the robot's
  skeleton from its forward kinematics (eqs. 2-3), the points near it (the region of interest,
  eqs. 5-7) over-segmented into superpixels by continuous k-means (Alg. 1), superpixels touching
  the skeleton taken for the robot, those near a gripper for the operated object and those near
  an arm for its obstacles (eqs. 9, 11, 12), a sphere model of the arms learnt from the robot's
  points (Alg. 3, eq. 10), and per arm the nearest obstacle point, its filtered position and the
  avoidance velocity (eqs. 13, 16). It runs on the embedded baxter_scene; a recorded session
  plays through it with depth_images + depth_to_cloud + joint_states instead (see
  plugins/sources/joint_states/README.md).
clock: scene
stages:
  scene:
    use: baxter_scene
    params:
      frames: 300
      seed: 1
      hand_clearance: 0.08
      camera_from_robot: &camera_from_robot [0, -0.427550, 2.469251, 3.141592653589793, 0.9, 1.5707963267948966]

  fk:
    use: forward_kinematics
    inputs: { joints: scene.joints }
    params:
      camera_from_robot: {xyz: [0, -0.427550, 2.469251], rpy: [3.141592653589793, 0.9, 1.5707963267948966]}
      points_per_link: 5
      chains:
        - name: left
          base:  # left_torso_arm_mount, then left_s0's origin in the mount
            - {xyz: [0.024645, 0.219645, 0.118588], rpy: [0, 0, 0.7854]}
            - {xyz: [0.055695, 0, 0.011038], rpy: [0, 0, 0]}
          rows:  # standard DH, Ju, Yang, Ma et al. 2014: m, rad
            - {d: 0.27035, a: 0.069, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 1.5707963267948966}
            - {d: 0.36435, a: 0.069, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 0}
            - {d: 0.37429, a: 0.010, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 0}
            - {d: 0.229525, a: 0, alpha: 0, theta_offset: 0}
          joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
        - name: right
          base:  # right_torso_arm_mount, then right_s0's origin in the mount
            - {xyz: [0.024645, -0.219645, 0.118588], rpy: [0, 0, -0.7854]}
            - {xyz: [0.055695, 0, 0.011038], rpy: [0, 0, 0]}
          rows:
            - {d: 0.27035, a: 0.069, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 1.5707963267948966}
            - {d: 0.36435, a: 0.069, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 0}
            - {d: 0.37429, a: 0.010, alpha: -1.5707963267948966, theta_offset: 0}
            - {d: 0, a: 0, alpha: 1.5707963267948966, theta_offset: 0}
            - {d: 0.229525, a: 0, alpha: 0, theta_offset: 0}
          joints: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
        - name: torso
          movable: false
          base: {xyz: [0, 0, -0.924], rpy: [0, 0, 0]}  # the floor under the pedestal
          rows:
            - {d: 0.862, a: 0, alpha: 0, theta_offset: 0}   # pedestal column to z = -0.062
            - {d: 0.748, a: 0, alpha: 0, theta_offset: 0}   # torso to head_pan, z = 0.686
            - {d: 0.064, a: 0.04, alpha: 0, theta_offset: 0}  # head, (0.04, 0, 0.75)
          joints: [null, null, null]
        # The torso's front face and top as fixed lines 10 cm apart, x_k every 8 cm along them
        # (rows of 0.4 m, points_per_link 5): eq. 9 calls a superpixel robot when one of its
        # points lies within d_th of an x_k, and the torso (0.30 m wide) is wider than 2 d_th,
        # so its centre line alone would leave its surface to be taken for an obstacle of the
        # arms beside it. The scene's torso: front face x = 0.07, top z = 0.48, |y| <= 0.15.
        - name: torso_front
          movable: false
          base: {xyz: [0.07, -0.10, -0.32], rpy: [0, 0, 0]}
          rows:
            - {d: 0.4, a: 0, alpha: 0, theta_offset: 0}
            - {d: 0.4, a: 0, alpha: 0, theta_offset: 0}
            - {d: 0, a: 0.1, alpha: 0, theta_offset: 1.5707963267948966}
            - {d: -0.4, a: 0, alpha: 0, theta_offset: 0}
            - {d: -0.4, a: 0, alpha: 0, theta_offset: 0}
            - {d: 0, a: 0.1, alpha: 0, theta_offset: 0}
            - {d: 0.4, a: 0, alpha: 0, theta_offset: 0}
            - {d: 0.4, a: 0, alpha: 0, theta_offset: 0}
          joints: [null, null, null, null, null, null, null, null]
        - name: torso_top
          movable: false
          base: {xyz: [-0.21, -0.10, 0.48], rpy: [0, 0, 0]}
          rows:
            - {d: 0, a: 0.28, alpha: 0, theta_offset: 0}
            - {d: 0, a: 0.1, alpha: 0, theta_offset: 1.5707963267948966}
            - {d: 0, a: 0.28, alpha: 0, theta_offset: 1.5707963267948966}
            - {d: 0, a: 0.1, alpha: 0, theta_offset: -1.5707963267948966}
            - {d: 0, a: 0.28, alpha: 0, theta_offset: -1.5707963267948966}
          joints: [null, null, null, null, null]

  roi:
    use: skeleton_roi
    inputs: { cloud: scene.cloud, skeleton: fk.skeleton }
    params: { r_roi: 0.4 }              # the seed's, section 3.1

  superpixels:
    use: superpixel_kmeans
    inputs: { cloud: roi.cloud }
    # k_s = 60, not the seed's 30, which Remark 3 chose by pilot experiments on its scene: here
    # 30 superpixels over ~55 000 ROI points join the gripper to the table (docs/baxter.md).
    params: { k: 60, seed: 1 }

  selfid:
    use: self_identification
    inputs: { cloud: roi.cloud, clusters: superpixels.clusters, distance: roi.distance,
              skeleton: fk.skeleton }
    # d_th = 80 mm, not the seed's 50 (Remark 5 picks it from its scene's ground truth): this
    # scene's shoulder is 9 cm thick, so no point of it lies within 5 cm of the skeleton
    # (docs/baxter.md); d_pd and d_obs are the seed's.
    params: { d_th: 0.08, d_pd: 0.3, d_obs: 0.3 }

  spheres:
    use: sphere_skeleton
    inputs: { cloud: roi.cloud, categories: selfid.categories, skeleton: fk.skeleton,
              nearest: roi.nearest }    # eq. 6 found each point's nearest x_k already

  collision:
    use: collision_predictor
    inputs: { cloud: roi.cloud, categories: selfid.categories, spheres: spheres.spheres }

  collisions_out:
    use: collision_jsonl
    inputs: { collisions: collision.collisions }
    params: { path: collisions.jsonl }


  pictures:
    use: render_robot_png
    inputs: { cloud: scene.cloud, categories: selfid.categories, index_map: roi.index_map,
              skeleton: fk.skeleton, spheres: spheres.spheres, collisions: collision.collisions }
    params: { path: pictures, every: 30 }
