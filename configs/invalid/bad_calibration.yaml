# frames.calibration names a file with three errors, reported at their lines in that file.
graph: bad_calibration
hosts: [m]
frames:
  calibration: [calibration/bad_rig.yaml, calibration/missing.yaml]
components:
  source: { type: util.probe_source, host: m, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
