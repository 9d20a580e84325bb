# Simulated scans
cell: robots/platform1.cell.yaml
seed: 1
resolution: [64, 48]
parts_per_fill: 10
scans:
  - {dir: "0000", parts: 10, estimates: 3}
