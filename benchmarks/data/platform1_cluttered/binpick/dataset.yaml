# Simulated scans (binpick sim layer); each directory is a recorded-scan directory.
cell: robots/platform1_cluttered.cell.yaml
seed: 1
resolution: [160, 120]
parts_per_fill: 15
scans:
  - {dir: 0000, parts: 15, estimates: 14}
  - {dir: 0001, parts: 14, estimates: 13}
  - {dir: 0002, parts: 13, estimates: 12}
  - {dir: 0003, parts: 12, estimates: 11}
  - {dir: 0004, parts: 11, estimates: 10}
  - {dir: 0005, parts: 10, estimates: 9}
  - {dir: 0006, parts: 9, estimates: 8}
  - {dir: 0007, parts: 8, estimates: 7}
  - {dir: 0008, parts: 7, estimates: 6}
  - {dir: 0009, parts: 6, estimates: 5}
