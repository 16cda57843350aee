# sccli built-in mechanism library.
#
# Each entry: type (leg model), platform, legs, and a one-line description.
# Lengths in metres, angles in radians (or strings such as "135deg").

five_bar_paper:
  type: planar_rotary_rod
  platform: point2
  description: Planar five-bar of the paper, a = l = 1 m, m = 1.12 m
  source: Paper section 4 (eq. 11, Fig. 1) and section 6.1 (geometry)
  # Simple documented values (the paper gives none): the five-bar stands in a vertical
  # plane, gravity along -y; uniform 1 kg arms of 1 m (inertia about the motor axis
  # m l^2 / 3), 0.5 kg rods, a 0.5 kg end point; direct drive.
  dynamics:
    source: simple documented values (uniform 1 kg arms, 0.5 kg rods, 0.5 kg end point)
    gravity: [0.0, -9.81]
    actuators: {inertia: 0.3333333333333333, mass: 1.0, centre: 0.5}
    rods: {mass: 0.5}
    platform: {mass: 0.5}
  legs:
    - {base: [1.0, 0.0], arm: 1.0, rod: 1.12}    # chain 1 at (+a_1, 0)
    - {base: [-1.0, 0.0], arm: 1.0, rod: 1.12}   # chain 2 at (-a_2, 0)

# HEXA-type 6-RUS (paper section 6.2). The paper's dimensions are in its references [8],
# [9], which we do not have; this is a HEXA-type geometry (a published 6-RUS layout,
# see docs/mechanisms.md), NOT the paper's robot:
#   base joints at radius 0.364 m, pair centres at 90, 210, 330 deg, joints at centre
#   +-8 deg; each actuator axis horizontal and tangent to the base circle at its joint
#   (counter-clockwise), the arm swinging in the vertical plane through the radius;
#   arm 0.24 m, rod 0.56 m; platform joints at radius 0.073 m, pair centres 90, 210,
#   330 deg, joints at centre +-22 deg.
# Pairing: base joint at centre -8 deg <-> platform joint at centre -22 deg, +8 <-> +22
# (the nearest platform joint; rods of a pair do not cross).
# Chain numbering: counter-clockwise seen from above, starting with the pair centred at
# 330 deg: chains 1, 2 at 322, 338 deg; 3, 4 at 82, 98 deg; 5, 6 at 202, 218 deg.
# Actuator angle theta: 0 with the arm horizontal and pointing outwards, positive
# downwards (about the tangent axis).
hexa_paper:
  type: spatial_rotary_rod
  platform: spatial_pose
  description: HEXA-type 6-RUS (a published layout, not the paper's own dimensions)
  source: HEXA-type 6-RUS layout (docs/mechanisms.md), used for the paper's section 6.2 example
  # Plausible values (the HEXA's masses are not published in what we have): 0.3 kg
  # aluminium arms (m l^2 / 3), 0.1 kg carbon rods, a 1 kg platform disc of radius 0.1 m,
  # direct-drive motors with a 5e-5 kg m^2 rotor; gravity along -z.
  dynamics:
    source: plausible values (0.3 kg arms, 0.1 kg rods, 1 kg platform), not published ones
    gravity: [0.0, 0.0, -9.81]
    actuators: {inertia: 0.00576, mass: 0.3, centre: 0.12, rotor: 5.0e-5, gear: 1.0}
    rods: {mass: 0.1}
    platform: {mass: 1.0, inertia: [0.0025, 0.0025, 0.005]}
  legs:
    - {base: {r: 0.364, angle: 322deg}, axis: {r: 1, angle: 52deg}, zero: {r: 1, angle: 322deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 308deg}}
    - {base: {r: 0.364, angle: 338deg}, axis: {r: 1, angle: 68deg}, zero: {r: 1, angle: 338deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 352deg}}
    - {base: {r: 0.364, angle: 82deg}, axis: {r: 1, angle: 172deg}, zero: {r: 1, angle: 82deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 68deg}}
    - {base: {r: 0.364, angle: 98deg}, axis: {r: 1, angle: 188deg}, zero: {r: 1, angle: 98deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 112deg}}
    - {base: {r: 0.364, angle: 202deg}, axis: {r: 1, angle: 292deg}, zero: {r: 1, angle: 202deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 188deg}}
    - {base: {r: 0.364, angle: 218deg}, axis: {r: 1, angle: 308deg}, zero: {r: 1, angle: 218deg}, arm: 0.24, rod: 0.56, attach: {r: 0.073, angle: 232deg}}

# Delta (3-RUS with parallelogram forearms, translating platform). Dimensions of the
# ABB FlexPicker IRB 360 example in R. L. Williams II, "The Delta Parallel Robot:
# Kinematics Solutions", Ohio University, internet publication (2015/2016): base
# triangle side sB = 0.567 m, platform triangle side sP = 0.076 m, upper legs
# L = 0.524 m, lower legs (parallelograms) l = 1.244 m, parallelogram width h = 0.131 m.
# Each parallelogram is modelled by one rod of length l from the elbow midpoint to the
# platform point at wP = sqrt(3)/6 sP from the platform centre (h drops out); actuated
# joints at wB = sqrt(3)/6 sB from the base centre, at -90, 30, 150 deg as in Williams
# (B1 = (0, -wB, 0)). theta: 0 with the arm horizontal outwards, positive downwards.
delta_williams:
  type: spatial_rotary_rod
  platform: point3
  description: Delta robot (ABB FlexPicker IRB 360 dimensions, Williams 2015)
  source: R. L. Williams II, The Delta Parallel Robot - Kinematics Solutions (2015), example
  # Plausible values for an IRB 360-sized Delta (ABB publishes the payload, 1 kg for the
  # IRB 360-1/1130, not the link masses): 1 kg upper arms (m L^2 / 3), 0.4 kg per
  # parallelogram, a 0.3 kg travelling plate, a 1.2e-4 kg m^2 rotor through a 20:1 gear;
  # gravity along -z. The 1 kg payload is the scenario's (delta_line).
  dynamics:
    source: plausible values for an IRB 360-sized Delta (link masses are not published)
    gravity: [0.0, 0.0, -9.81]
    actuators: {inertia: 0.09152, mass: 1.0, centre: 0.262, rotor: 1.2e-4, gear: 20.0}
    rods: {mass: 0.4}
    platform: {mass: 0.3}
  legs:
    - {base: {r: 0.1636788013152589, angle: -90deg}, axis: {r: 1, angle: 0deg}, arm: 0.524, rod: 1.244, attach: {r: 0.02193931022920578, angle: -90deg}}
    - {base: {r: 0.1636788013152589, angle: 30deg}, axis: {r: 1, angle: 120deg}, arm: 0.524, rod: 1.244, attach: {r: 0.02193931022920578, angle: 30deg}}
    - {base: {r: 0.1636788013152589, angle: 150deg}, axis: {r: 1, angle: 240deg}, arm: 0.524, rod: 1.244, attach: {r: 0.02193931022920578, angle: 150deg}}

# Stewart-Gough 6-UPS, symmetric example geometry (semi-regular hexagons, the common
# textbook layout; the numbers are ours, not from a publication): base joints at radius
# 0.5 m in pairs at 0, 120, 240 deg +-15 deg; platform joints at radius 0.3 m in pairs
# at 60, 180, 300 deg +-15 deg; each base joint connects to the nearest platform joint
# of the neighbouring pair. Chain numbering: base joints at -15, 15, 105, 135, 225, 255 deg.
stewart_6ups:
  type: prismatic
  platform: spatial_pose
  description: Stewart-Gough 6-UPS, symmetric example geometry (0.5 m / 0.3 m radii)
  source: symmetric example geometry
  # Plausible values: 2 kg moving piston per leg, 3 kg per leg (half at the platform),
  # a 10 kg platform disc of radius 0.3 m; gravity along -z.
  dynamics:
    source: plausible values (10 kg platform, 3 kg legs, 2 kg pistons)
    gravity: [0.0, 0.0, -9.81]
    actuators: {inertia: 2.0}
    rods: {mass: 3.0}
    platform: {mass: 10.0, inertia: [0.225, 0.225, 0.45]}
  legs:
    - {base: {r: 0.5, angle: -15deg}, attach: {r: 0.3, angle: -45deg}}
    - {base: {r: 0.5, angle: 15deg}, attach: {r: 0.3, angle: 45deg}}
    - {base: {r: 0.5, angle: 105deg}, attach: {r: 0.3, angle: 75deg}}
    - {base: {r: 0.5, angle: 135deg}, attach: {r: 0.3, angle: 165deg}}
    - {base: {r: 0.5, angle: 225deg}, attach: {r: 0.3, angle: 195deg}}
    - {base: {r: 0.5, angle: 255deg}, attach: {r: 0.3, angle: 285deg}}

# Planar 3-RRR, symmetric example geometry: actuated joints at radius 0.5 m at 90, 210,
# 330 deg, arms 0.3 m, rods 0.3 m, platform joints at radius 0.1 m at the same angles.
rrr3_symmetric:
  type: planar_rotary_rod
  platform: planar_pose
  description: Planar 3-RRR, symmetric example geometry (0.5 m base, 0.3 m links)
  source: symmetric example geometry
  # Plausible values, horizontal plane (no gravity): 0.2 kg arms (m l^2 / 3), 0.1 kg
  # rods, a 0.3 kg platform disc of radius 0.1 m.
  dynamics:
    source: plausible values (horizontal plane, 0.2 kg arms, 0.1 kg rods, 0.3 kg platform)
    actuators: {inertia: 0.006, mass: 0.2, centre: 0.15}
    rods: {mass: 0.1}
    platform: {mass: 0.3, inertia: 0.0015}
  legs:
    - {base: {r: 0.5, angle: 90deg}, arm: 0.3, rod: 0.3, attach: {r: 0.1, angle: 90deg}}
    - {base: {r: 0.5, angle: 210deg}, arm: 0.3, rod: 0.3, attach: {r: 0.1, angle: 210deg}}
    - {base: {r: 0.5, angle: 330deg}, arm: 0.3, rod: 0.3, attach: {r: 0.1, angle: 330deg}}

# Planar 3-RPR, symmetric example geometry: base joints at radius 0.5 m at 90, 210,
# 330 deg; platform joints at radius 0.1 m at 30, 150, 270 deg (offset by 60 deg, so
# that the legs are not concurrent at the home pose).
rpr3_symmetric:
  type: prismatic
  platform: planar_pose
  description: Planar 3-RPR, symmetric example geometry (0.5 m base, 0.1 m platform)
  source: symmetric example geometry
  # Plausible values, horizontal plane (no gravity): 0.5 kg moving part per leg, 0.4 kg
  # legs, a 0.3 kg platform disc of radius 0.1 m.
  dynamics:
    source: plausible values (horizontal plane, 0.5 kg pistons, 0.4 kg legs, 0.3 kg platform)
    actuators: {inertia: 0.5}
    rods: {mass: 0.4}
    platform: {mass: 0.3, inertia: 0.0015}
  legs:
    - {base: {r: 0.5, angle: 90deg}, attach: {r: 0.1, angle: 30deg}}
    - {base: {r: 0.5, angle: 210deg}, attach: {r: 0.1, angle: 150deg}}
    - {base: {r: 0.5, angle: 330deg}, attach: {r: 0.1, angle: 270deg}}
