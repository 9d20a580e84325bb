# Nominal mount of platform 2's structured-light sensor on the tool (from the tool
# drawing). `binpick calibrate ... --out` writes a measured replacement of this file.
mount: hand
flange_from_sensor: {xyz: [0.12, 0, 0.08], quat_wxyz: [1, 0, 0, 0]}
provenance:
  method: nominal
