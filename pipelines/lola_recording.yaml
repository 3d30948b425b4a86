pipeline: lola_recording
doc: >
  Lola's pipeline (lola.yaml) on the real recording from Lola's head camera (lepp3's example
  recording: a walking platform with three obstacles). The four frames loop, since they are
  fewer than noc_real, and the robot's own feet, close below the camera, are cropped away.
extends: lola.yaml
frames: 30
stages:
  source:
    use: pcd_sequence
    params: { path: ../../shared/data/lola_recording, format: lepp3, loop: true }
  feet:                                        # the robot's own feet, in front of its toes
    use: crop_box
    inputs: { cloud: world.cloud }
    params: { min: [-1.0, -1.0, -0.5], max: [0.6, 1.0, 0.5], negative: true }
  voxel:
    inputs: { cloud: feet.cloud }
  pictures:                                    # what the pipeline saw, every 10th frame
    use: render_png
    inputs: { obstacles: tracker.real, pose: source.pose, cloud: source.cloud, clusters: segmenter.clusters }
    params: { path: pictures, every: 10 }
