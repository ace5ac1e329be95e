# Static transforms of the pipeline_check rig (frames.calibration of pipeline_check.yaml):
# parent_T_child, points of `child` into `parent`; translation in metres, rotation a unit
# quaternion x y z w (or rpy_deg: [roll, pitch, yaw]).
transforms:
  # The synthetic camera 2.5 m above the floor, looking straight down (optical z along -world z).
  - { parent: world, child: camera, translation: [1.0, 0.0, 2.5], rpy_deg: [180, 0, 0] }
