# Camera poses of scenario 'lab' (configs/scenarios/lab.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: kinect1_optical, translation: [0.3, 0.3, 2.7], rotation: [-0.728741752, 0.360926966, -0.258283018, 0.52149503] }
  - { parent: world, child: kinect2_optical, translation: [8.7, 6.7, 2.7], rotation: [0.360926966, 0.728741752, -0.52149503, -0.258283018] }
  - { parent: robot_base, child: robot_camera_optical, translation: [0.3, 0, 1.05], rotation: [0.5, -0.5, 0.5, -0.5] }
