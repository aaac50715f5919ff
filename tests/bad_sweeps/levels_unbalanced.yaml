# A full factorial of 2 x 3 cells cannot hold 10 draws in equal replicates.
# expect: levels_unbalanced.yaml:4: draws: draws (10) must be a whole multiple of the 6 cells of the levels items
base: ../../configs/paper/sine.yaml
draws: 10
vary:
  - {key: actuation.delay, levels: [0, 0.02]}
  - {key: sensors.position_std, levels: [0, 0.01, 0.02]}
