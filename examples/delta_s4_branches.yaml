# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# The Delta's lowest reachable point on its axis, (0, 0, -1.7623) m: all three chains fully
# extended at once (arm and rod in line), an S4 point with a null space of dimension 3. A
# vertical line through it keeps the three-fold symmetry: four branches cross there, with
# tangents (0, 1, +-1, +-1) / sqrt(3) in (s, theta), eight half-branches (one per working-mode
# combination), all going up into the workspace.
#   scp classify examples/delta_s4_branches.yaml --branches
#   scp track examples/delta_s4_branches.yaml      # down to the point, then switch
name: delta_s4_branches
description: Delta vertical line through its lowest point (all chains extended, S4)
mechanism: delta_williams
path:
  type: line
  start: [0.0, 0.0, -2.0623092568180725]   # 0.3 m below the point: s = 0.3 there
  direction: [0.0, 0.0, 1.0]
start:
  s: 0.5
  modes: [1, 1, 1]
classify:
  direction: -1
  max_arc: 1.5
run:
  duration: 8.0
  b: 0.3              # towards the point (s decreasing)
  normalize: true     # b is the speed along the curve
  transient: 2.0
  branch: switch
