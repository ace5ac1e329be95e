# The recorder under load, on two hosts: sim.rgbd (kinect_a of the demo, with its cloud) and
# sim.tof (tof_top) on client1 with a recorder of depth, camera_info, ToF frames and truth masks
# beside them (4 MiB chunks); sim.truth and sim.detections on the master with a second recorder.
# components/record/README.md and components/sim/README.md quote its 6 s run.
graph: record_check
dds: { domain: 47 }
hosts: [master, client1]
components:
  kinect_a:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_a, publish_cloud: true }
    outputs: { depth: kinect_a/depth, camera_info: kinect_a/camera_info, cloud: { topic: kinect_a/points, external: true } }
  tof_top:
    type: sim.tof
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: tof_top }
    outputs: { frame: tof_top/frame, truth_mask: tof_top/truth_mask }
  record_client:
    type: sink.record
    host: client1
    params: { file: report/record_client.mcap, overwrite: true, chunk_kib: 4096 }
    inputs:
      depth_image: kinect_a/depth
      camera_info: kinect_a/camera_info
      tof_frame: tof_top/frame
      human_segmentation: tof_top/truth_mask
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/demo.yaml, rate_hz: 10 }
    outputs: { truth: truth, human_clouds: humans, odometry: odometry }
  detections:
    type: sim.detections
    host: master
    inputs: { truth: truth }
    outputs: { detections: detections }
  record_master:
    type: sink.record
    host: master
    params: { file: report/record_master.mcap, overwrite: true }
    inputs: { ground_truth: truth, human_clouds: humans, odometry: odometry, detections: detections }
