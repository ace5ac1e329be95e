# Camera poses of scenario 'marker_lab' (configs/scenarios/marker_lab.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: marker_cam1_optical, translation: [0.3, 0.3, 2], rotation: [-0.705434489, 0.327781079, -0.264809544, 0.569910214] }
  - { parent: world, child: marker_cam2_optical, translation: [6.7, 0.3, 1.7], rotation: [-0.685238075, -0.318396789, 0.276021766, 0.594040614] }
  - { parent: world, child: marker_cam3_optical, translation: [6.7, 5.7, 2.2], rotation: [0.333679497, 0.718128775, -0.553828974, -0.257337374] }
  - { parent: robot_base, child: robot_camera_optical, translation: [0.3, 0, 1.05], rotation: [0.5, -0.5, 0.5, -0.5] }
