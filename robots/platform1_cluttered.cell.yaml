# Platform 1 in a cluttered cell: the robot, tool, sensor and bin of platform1.cell.yaml
# (keep the two in step), with the fixtures of a production cell around the bin and a
# place position on a conveyor behind a safety fence, so the part is carried from the
# bin over or around the fence on every pick (the plan covers the whole cycle: the move
# to the place with the part and back to the scan pose). Fixture sizes are assumed,
# typical of a small cell, not measured on the paper's platform.
#
# Platform 1 of Ellekilde et al. (Section V): a KUKA KR5 sixx R650 with a tool unit
# carrying a structured-light sensor and two Gimatic GS-20 class pneumatic parallel
# grippers (stroke 10.4 mm), one with jaws for the part's narrow direction and one for
# its wide direction. Units: metres, radians, seconds. Frames: `base` = the robot's
# base_link; flange_from_* poses are in the flange frame (z out of the flange).
name: platform1_cluttered
description: KUKA KR5 sixx R650, two GS-20 parallel grippers, tool-mounted structured-light sensor
robot:
  urdf: kr5_sixx_r650.urdf
  base_link: base_link
  tip_link: flange
  home: [0, -1.5708, 1.5708, 0, 1.5708, 0]
  # KUKA does not publish joint accelerations; these reach full speed in about 0.4 s.
  max_acceleration: [16.4, 13.1, 16.4, 17.9, 17.9, 28.8]
tool:
  name: dual_gs20_with_sensor
  collision:
    - {name: tool_plate, box: [0.10, 0.13, 0.05], pose: {xyz: [0, 0, 0.025], quat_wxyz: [1, 0, 0, 0]}}
    - {name: sensor_housing, box: [0.05, 0.11, 0.04], pose: {xyz: [0.075, 0, 0.035], quat_wxyz: [1, 0, 0, 0]}}
  tcps:
    - name: narrow
      type: parallel
      # TCP between the jaws, 4 mm short of their tips; x = closing direction.
      flange_from_tcp: {xyz: [-0.02, 0.035, 0.132], quat_wxyz: [1, 0, 0, 0]}
      stroke: 0.0104
      max_opening: 0.018
      jaw: {thickness: 0.004, width: 0.010, length: 0.040, tip_depth: 0.004}
      # Grip force per jaw (N) at 6 bar: a 20 mm class piston gives about 190 N; a third
      # of it per jaw after the wedge mechanism and jaw lever is an assumed catalogue-style
      # figure, not a measured one.
      grip_force: 60
      body:
        - {name: gs20_narrow, box: [0.040, 0.030, 0.050], pose: {xyz: [0, 0, -0.057], quat_wxyz: [1, 0, 0, 0]}}
    - name: wide
      type: parallel
      flange_from_tcp: {xyz: [-0.02, -0.035, 0.132], quat_wxyz: [1, 0, 0, 0]}
      stroke: 0.0104
      max_opening: 0.026
      jaw: {thickness: 0.004, width: 0.010, length: 0.040, tip_depth: 0.004}
      # Grip force per jaw (N) at 6 bar: a 20 mm class piston gives about 190 N; a third
      # of it per jaw after the wedge mechanism and jaw lever is an assumed catalogue-style
      # figure, not a measured one.
      grip_force: 60
      body:
        - {name: gs20_wide, box: [0.040, 0.030, 0.050], pose: {xyz: [0, 0, -0.057], quat_wxyz: [1, 0, 0, 0]}}
sensor:
  calibration: platform1.calib.yaml
  resolution: [640, 480]
  fov_deg: [58, 45]
  range: [0.25, 0.90]
bin:
  # A small-load carrier of about 400 x 300 mm outside (VDA KLT 4147 class).
  base_from_bin: {xyz: [0.42, 0, 0.0], quat_wxyz: [1, 0, 0, 0]}
  inner_size: [0.35, 0.26, 0.13]
  wall_thickness: 0.006
  floor_thickness: 0.006
scan_poses:
  - name: above_bin   # sensor 0.50 m above the bin floor's centre, looking straight down
    joints: [0, -1.1189, 1.2123, 0, 1.4774, 0]
place:
  name: conveyor   # the part held about 8 cm above the belt, the flange pointing down
  joints: [-1.35, -0.75, 1.55, 0, 0.7708, 0]
static_geometry:
  - {name: table, box: [1.2, 0.9, 0.05], pose: {xyz: [0.3, 0, -0.031], quat_wxyz: [1, 0, 0, 0]}}
  # A belt conveyor along x on the robot's +y side, its belt 75 mm above the table.
  - {name: conveyor, box: [0.80, 0.20, 0.08], pose: {xyz: [0.15, 0.53, 0.035], quat_wxyz: [1, 0, 0, 0]}}
  # A guard fence between the bin and the conveyor, 0.35 m high: the part goes over it
  # or round its end near the robot.
  - {name: fence, box: [0.60, 0.02, 0.36], pose: {xyz: [0.45, 0.30, 0.17], quat_wxyz: [1, 0, 0, 0]}}
  # A second bin (the next batch) beside the first, on the -y side, closed by its lid.
  - {name: second_bin, box: [0.40, 0.30, 0.15], pose: {xyz: [0.42, -0.33, 0.075], quat_wxyz: [1, 0, 0, 0]}}
  # A mast at the far corner with a light beam over the bin's far end.
  - {name: sensor_mast, box: [0.06, 0.06, 1.00], pose: {xyz: [0.78, -0.25, 0.50], quat_wxyz: [1, 0, 0, 0]}}
  - {name: light_beam, box: [0.06, 0.50, 0.06], pose: {xyz: [0.78, 0.0, 0.97], quat_wxyz: [1, 0, 0, 0]}}
# The pick cycle's time besides planning and the planned motion (assumed figures): the
# structured-light scan with pose estimation, and the gripper's close and open (the
# move to the place and back is planned here).
cycle:
  scan: 1.0
  overhead: 1.0
