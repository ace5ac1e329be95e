# Camera poses of scenario 'demo' (configs/scenarios/demo.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: kinect_a_optical, translation: [0.3, 0.3, 2.6], rotation: [-0.731869577, 0.371946602, -0.258691303, 0.509020096] }
  - { parent: world, child: kinect_b_optical, translation: [7.7, 5.7, 2.6], rotation: [0.371946602, 0.731869577, -0.509020096, -0.258691303] }
  - { parent: world, child: marker_cam_optical, translation: [7.7, 0.3, 2.4], rotation: [-0.716601976, -0.364187388, 0.269505123, 0.530298164] }
  - { parent: world, child: tof_top_optical, translation: [4, 3, 2.95], rotation: [1, 0, 0, -0] }
