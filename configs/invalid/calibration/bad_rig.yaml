# The calibration file of configs/invalid/bad_calibration.yaml.
transforms:
  - { parent: world, child: cam1, translation: [0, 0, 2], rotation: [0, 0, 0, 2] }
  - { parent: world, child: cam2, rotation: [0, 0, 0, 1] }
  - { parent: world, child: cam3, translation: [0, 0, 2], rotation: [0, 0, 0, 1] }
  - { parent: rig, child: cam3, translation: [0, 0, 2], rpy_deg: [0, 0, 90] }
