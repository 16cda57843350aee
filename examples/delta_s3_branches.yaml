# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# A constructed spatial Type B point: the Delta robot with chain 1's arm at -150 deg and its
# rod in the plane of the arm and the actuator axis (d_11 = 0, at (1.0773, -0.2266, -0.049) m),
# and a line through that point normal to the rod (j_s,1 = 0): an S3 point at s = 0.2, where
# two branches cross (along one, chain 1 passes its limit and changes its working mode).
#   scp classify examples/delta_s3_branches.yaml --branches --plot
#   scp track examples/delta_s3_branches.yaml          # continue straight through
name: delta_s3_branches
description: Delta line through a constructed S3 point (chain 1 at a limit), tracked through
mechanism: delta_williams
path:
  type: line
  start: [0.9941305728740572, -0.40688754443012765, -0.02498077692923696]
  direction: [0.41602514716892197, 0.9013878188659973, -0.1200961153538154]
start:
  s: 0.05
  modes: [1, 1, 1]
classify:
  max_arc: 3.0
run:
  duration: 6.0
  b: -0.1            # the sign that moves s up, towards the point
  normalize: true     # |nu| of the Delta is small: b is the speed along the curve
  transient: 2.0
  branch: continue
