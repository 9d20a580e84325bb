# Platform 1 of Ellekilde et al. (Section V): a KUKA KR5 sixx R650 with a tool unit
# carrying a structured-light sensor and two Gimatic GS-20 class pneumatic parallel
# grippers (stroke 10.4 mm), one with jaws for the part's narrow direction and one for
# its wide direction. Units: metres, radians, seconds. Frames: `base` = the robot's
# base_link; flange_from_* poses are in the flange frame (z out of the flange).
name: platform1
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
static_geometry:
  - {name: table, box: [1.2, 0.9, 0.05], pose: {xyz: [0.3, 0, -0.031], quat_wxyz: [1, 0, 0, 0]}}
# The pick cycle's time besides planning and the planned motion (assumed figures, not
# measured on the paper's platforms): the structured-light scan with pose estimation,
# and the gripper's close and open with the move to the place position and back.
cycle:
  scan: 1.0
  overhead: 3.0
