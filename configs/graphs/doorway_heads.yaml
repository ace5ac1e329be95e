# detector.topview_heads' accuracy scene (seed 003): the doorway's ceiling Kinect v1, its
# heads recorded with the truth for pteval (the command behind the detector README's figure):
#
#   ptgraph run configs/graphs/doorway_heads.yaml --local --clock sim --duration 60
#   pteval detections report/doorway_heads.mcap --scenario configs/scenarios/doorway.yaml --seen-at head
graph: doorway_heads
dds: { domain: 49 }
hosts: [door]
frames:
  calibration: ../calibration/doorway.yaml   # `ptsim calibration configs/scenarios/doorway.yaml`

components:
  ceiling_camera:
    type: sim.rgbd
    host: door
    params: { camera: ceiling, scenario: configs/scenarios/doorway.yaml, publish_cloud: false }
    outputs: { depth: door/depth, camera_info: door/camera_info }
  heads:
    type: detector.topview_heads
    host: door
    params:
      h_m: 0.15
      min_height_m: 1.0
      camera: ceiling   # the scenario's name, for pteval detections --scenario
      # The walls and the lintel with 5 cm around them, as configs/graphs/doorway_counter.yaml.
      exclude: "-0.05 2.875 0 2.45 3.125 2.9; 3.55 2.875 0 6.05 3.125 2.9; 2.35 2.875 2.05 3.65 3.125 2.9"
    inputs: { depth: door/depth, camera_info: door/camera_info }
    outputs: { detections: door/heads }
  truth:
    type: sim.truth
    host: door
    params: { scenario: configs/scenarios/doorway.yaml }
    outputs: { truth: truth }
  record:
    type: sink.record
    host: door
    params: { file: report/doorway_heads.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      detections: { topic: door/heads, depth: 2000 }
