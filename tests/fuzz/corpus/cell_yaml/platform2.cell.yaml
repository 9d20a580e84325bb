# Platform 2 of Ellekilde et al. (Section V): a KUKA KR30 HA with a tool unit carrying
# the structured-light sensor and a standard 2.5-bellow 32 mm suction cup.
# Units: metres, radians, seconds. Frames as in platform1.cell.yaml.
name: platform2
description: KUKA KR30 HA, 32 mm 2.5-bellow suction cup, tool-mounted structured-light sensor
robot:
  urdf: kr30_ha.urdf
  base_link: base_link
  tip_link: flange
  home: [0, -1.5708, 1.5708, 0, 1.5708, 0]
  # KUKA does not publish joint accelerations; these reach full speed in about 0.4 s.
  max_acceleration: [6.1, 5.5, 6.1, 11.3, 10.7, 14.0]
tool:
  name: suction_with_sensor
  collision:
    - {name: tool_plate, box: [0.14, 0.14, 0.06], pose: {xyz: [0, 0, 0.03], quat_wxyz: [1, 0, 0, 0]}}
    - {name: sensor_housing, box: [0.07, 0.16, 0.06], pose: {xyz: [0.12, 0, 0.05], quat_wxyz: [1, 0, 0, 0]}}
    - {name: vacuum_tube, cylinder: {radius: 0.012, length: 0.20}, pose: {xyz: [0, 0, 0.16], quat_wxyz: [1, 0, 0, 0]}}
  tcps:
    - name: suction
      type: suction
      # TCP at the cup's lip, z along the cup axis.
      flange_from_tcp: {xyz: [0, 0, 0.30], quat_wxyz: [1, 0, 0, 0]}
      cup: {diameter: 0.032, height: 0.040}
      # Vacuum below ambient (kPa): an ejector at 6 bar supply reaches 60-85 kPa at a
      # sealed cup; 60 kPa is the level cup suppliers size holding forces at.
      vacuum: 60
      variants: 6   # turns of the cup about its axis tried when the first is blocked (every 60 deg)
sensor:
  calibration: platform2.calib.yaml
  resolution: [640, 480]
  fov_deg: [58, 45]
  range: [0.50, 1.60]
bin:
  # A large container of about 800 x 600 mm outside.
  base_from_bin: {xyz: [1.30, 0, -0.40], quat_wxyz: [1, 0, 0, 0]}
  inner_size: [0.76, 0.56, 0.30]
  wall_thickness: 0.010
  floor_thickness: 0.010
scan_poses:
  - name: above_bin   # sensor 1.00 m above the bin floor's centre, looking straight down
    joints: [0, -0.9015, 1.9376, 0, 0.5347, 0]
static_geometry:
  - {name: floor, box: [4.0, 4.0, 0.05], pose: {xyz: [1.0, 0, -0.436], quat_wxyz: [1, 0, 0, 0]}}
# The pick cycle's time besides planning and the planned motion (assumed figures, not
# measured on the paper's platforms): the structured-light scan with pose estimation,
# and the gripper's close and open with the move to the place position and back.
cycle:
  scan: 1.0
  overhead: 3.0
