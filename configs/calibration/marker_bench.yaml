# Camera poses of scenario 'marker_bench' (configs/scenarios/marker_bench.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: marker_cam_optical, translation: [0.3, 3, 1.3], rotation: [-0.521875717, 0.495130894, -0.478085747, 0.503909865] }
