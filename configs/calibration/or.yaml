# Camera poses of scenario 'or' (configs/scenarios/or.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: kinect1_optical, translation: [0.3, 0.3, 2.7], rotation: [0.757385449, -0.351920163, 0.231768698, -0.498801314] }
  - { parent: world, child: kinect2_optical, translation: [6.7, 0.3, 2.7], rotation: [0.757385449, 0.351920163, -0.231768698, -0.498801314] }
  - { parent: world, child: kinect3_optical, translation: [6.7, 5.7, 2.7], rotation: [0.351920163, 0.757385449, -0.498801314, -0.231768698] }
  - { parent: world, child: kinect4_optical, translation: [0.3, 5.7, 2.7], rotation: [-0.351920163, 0.757385449, -0.498801314, 0.231768698] }
  - { parent: world, child: tof1_optical, translation: [2.3, 2.2, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: tof2_optical, translation: [3.5, 2.2, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: tof3_optical, translation: [4.7, 2.2, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: tof4_optical, translation: [2.3, 3.8, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: tof5_optical, translation: [3.5, 3.8, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: tof6_optical, translation: [4.7, 3.8, 2.95], rotation: [1, 0, 0, -0] }
  - { parent: world, child: marker_camera_optical, translation: [6.7, 3, 2.5], rotation: [0.609434765, 0.609434765, -0.358593457, -0.358593457] }
