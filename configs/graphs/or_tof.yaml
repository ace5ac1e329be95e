# The ToF propagator (seed 000) on the OR rig with the real ground-truth path: the four
# corner Kinects' per-user clouds (detector.users), fused on the master (fusion.users), sent to
# the ToF hosts over the table as their late ground truth. Each propagator's segmentation is
# recorded with sim.tof's truth masks for pteval (one recorder per topic of a type):
#
#   ptgraph run configs/graphs/or_tof.yaml --local --clock sim --speed 0.1 --duration 100
#   pteval masks report/or_tof2.mcap --truth-file report/or_tof2_truth.mcap \
#       --truth tof2/truth_mask --estimate tof2/humans
#
# It is the part of configs/graphs/or_supervision.yaml that runs today (marker fusion and the
# safety distance are not built), on the same hosts. At --speed 1 the seven hosts together on a
# 2-core machine keep up within a few skipped camera ticks (detector.users takes about 6 ms a
# frame); the figures in components/tof/README.md come from the command above.
graph: or_tof
dds: { domain: 47 }
hosts: [master, client1, client2, client3, client4, tof1, tof2]
frames:
  calibration: ../calibration/or.yaml

replicate:
  - count: 4
    components:
      kinect{i}:
        type: sim.rgbd
        host: client{i}
        params: { camera: "kinect{i}", scenario: configs/scenarios/or.yaml, publish_cloud: false }
        outputs: { depth: "kinect{i}/depth", camera_info: "kinect{i}/camera_info" }
      users{i}:
        type: detector.users
        host: client{i}
        params: { camera: "kinect{i}" }
        inputs: { depth: "kinect{i}/depth", camera_info: "kinect{i}/camera_info" }
        outputs: { users: users }
  - count: 2
    components:
      tof{i}:
        type: sim.tof
        host: "tof{i}"
        params: { camera: "tof{i}", scenario: configs/scenarios/or.yaml }
        outputs: { frame: "tof{i}/frame", truth_mask: "tof{i}/truth_mask" }
      propagator{i}:
        type: tof.propagator
        host: "tof{i}"
        inputs: { frame: "tof{i}/frame", ground_truth: humans }
        outputs: { segmentation: "tof{i}/humans" }
      record{i}:
        type: sink.record
        host: "tof{i}"
        params: { file: "report/or_tof{i}.mcap", overwrite: true }
        inputs: { human_segmentation: { topic: "tof{i}/humans", depth: 2000 } }
      record_truth{i}:
        type: sink.record
        host: "tof{i}"
        params: { file: "report/or_tof{i}_truth.mcap", overwrite: true }
        inputs: { human_segmentation: { topic: "tof{i}/truth_mask", depth: 2000 } }

components:
  fusion:
    type: fusion.users
    host: master
    inputs: { users: users }
    outputs: { fused: humans }
