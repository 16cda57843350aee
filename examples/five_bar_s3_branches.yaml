# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# A line tangent to chain 1's folded circle |p - B_1| = m - l = 0.12 m at 60 deg below the
# x axis: chain 1 is folded there with the path along its rod's normal, an S3 point
# (bifurcation I, Type B). Two branches cross: along one chain 1 passes the folded pose (its
# working mode changes), along the other it stays in its mode.
#   scp classify examples/five_bar_s3_branches.yaml --branches --plot
#   scp track examples/five_bar_s3_branches.yaml       # continue: chain 1 changes mode
name: five_bar_s3_branches
description: Five-bar line tangent to chain 1's folded circle (S3), tracked straight through
mechanism: five_bar_paper
path:
  type: line
  start: [0.8001923788646685, -0.25392304845413266]   # touch point - 0.3 * direction
  direction: [0.8660254037844386, 0.5]
start:
  s: 0.0
  modes: [1, 1]
run:
  duration: 8.0
  b: 3.0
  gain: 10.0
  transient: 2.0
  branch: continue
