object: t_part
priority_set: baseline
priority_levels: 3
grasps:
  - id: t001
    tool: wide
    object_from_tcp:
      xyz: [-0.03, 0.015000000000000001, 0]
      quat_wxyz: [0, 0.7071067811865476, 0.7071067811865475, 0]
    approach_in_tcp: [0, 0, 1]
    pregrasp_distance: 0.06
    priority: 2
  - id: t002
    tool: wide
    object_from_tcp:
      xyz: [-0.03, 0.015000000000000001, 0]
      quat_wxyz: [0.12278780396897283, -0.696364240320019, -0.6963642403200189, 0.12278780396897283]
    approach_in_tcp: [0, 0, 1]
    pregrasp_distance: 0.06
    priority: 2
