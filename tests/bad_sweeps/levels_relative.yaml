# Levels are values, not factors of the base.
# expect: levels_relative.yaml:6: vary[0].mode: choice, levels and draw_index values are absolute
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - {key: uncertainty.mass_scale, levels: [0.9, 1.1], mode: relative}
