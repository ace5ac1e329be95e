# Camera poses of scenario 'doorway' (configs/scenarios/doorway.yaml), written by ptsim calibration.
transforms:
  - { parent: world, child: ceiling_optical, translation: [3, 3, 2.75], rotation: [1, 0, 0, -0] }
  - { parent: world, child: kinect1_optical, translation: [0.3, 0.3, 2.5], rotation: [0.762614255, -0.352166668, 0.227476174, -0.492597935] }
  - { parent: world, child: kinect2_optical, translation: [5.7, 5.7, 2.5], rotation: [0.352166668, 0.762614255, -0.492597935, -0.227476174] }
