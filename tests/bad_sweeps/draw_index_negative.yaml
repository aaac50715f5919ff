# A draw's integer is draw_index + i, never negative.
# expect: draw_index_negative.yaml:6: vary[0].draw_index: expected a non-negative whole number, got '-1'
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - {key: sensors.seed, draw_index: -1}
