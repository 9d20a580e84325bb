# Simulated scans (binpick sim layer); each directory is a recorded-scan directory.
cell: robots/platform2_cluttered.cell.yaml
seed: 1
resolution: [160, 120]
parts_per_fill: 37
scans:
  - {dir: 0000, parts: 37, estimates: 28}
  - {dir: 0001, parts: 36, estimates: 27}
  - {dir: 0002, parts: 35, estimates: 26}
  - {dir: 0003, parts: 34, estimates: 24}
  - {dir: 0004, parts: 33, estimates: 22}
  - {dir: 0005, parts: 32, estimates: 21}
  - {dir: 0006, parts: 31, estimates: 20}
  - {dir: 0007, parts: 30, estimates: 19}
  - {dir: 0008, parts: 29, estimates: 18}
  - {dir: 0009, parts: 28, estimates: 17}
