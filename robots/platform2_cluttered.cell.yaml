# Platform 2 in a cluttered cell: the robot, tool, sensor and bin of platform2.cell.yaml
# (keep the two in step), with the fixtures of a production cell around the bin and a
# place position on a conveyor behind a safety fence, so the part is carried from the
# bin over or around the fence on every pick (the plan covers the whole cycle: the move
# to the place with the part and back to the scan pose). Fixture sizes are assumed,
# typical of a cell of this size, not measured on the paper's platform.
#
# Platform 2 of Ellekilde et al. (Section V): a KUKA KR30 HA with a tool unit carrying
# the structured-light sensor and a standard 2.5-bellow 32 mm suction cup.
# Units: metres, radians, seconds. Frames as in platform1.cell.yaml.
name: platform2_cluttered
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
place:
  name: conveyor   # the cup about 0.17 m above the belt, pointing down
  joints: [-1.2, -0.80, 2.10, 0, 0.2708, 0]
static_geometry:
  - {name: floor, box: [4.0, 4.0, 0.05], pose: {xyz: [1.0, 0, -0.436], quat_wxyz: [1, 0, 0, 0]}}
  # A belt conveyor along x on the robot's +y side, its belt 0.45 m above the floor.
  - {name: conveyor, box: [1.20, 0.40, 0.45], pose: {xyz: [0.47, 1.21, -0.19], quat_wxyz: [1, 0, 0, 0]}}
  # A guard fence between the bin and the conveyor, 1.0 m high.
  - {name: fence, box: [1.50, 0.03, 1.00], pose: {xyz: [1.25, 0.65, 0.09], quat_wxyz: [1, 0, 0, 0]}}
  # A second bin (the next batch) beside the first, on the -y side, closed by its lid.
  - {name: second_bin, box: [0.80, 0.60, 0.35], pose: {xyz: [1.30, -0.65, -0.235], quat_wxyz: [1, 0, 0, 0]}}
  # A mast at the far corner with a light beam over the bin's far end.
  - {name: sensor_mast, box: [0.08, 0.08, 2.00], pose: {xyz: [1.95, -0.50, 0.59], quat_wxyz: [1, 0, 0, 0]}}
  - {name: light_beam, box: [0.08, 1.00, 0.08], pose: {xyz: [1.95, 0.0, 1.55], quat_wxyz: [1, 0, 0, 0]}}
# The pick cycle's time besides planning and the planned motion (assumed figures): the
# structured-light scan with pose estimation, and the vacuum on and off (the move to the
# place and back is planned here).
cycle:
  scan: 1.0
  overhead: 1.0
