# A vary item with no keys would vary nothing: N identical draws.
# expect: empty_keys.yaml:6: vary[0].keys: needs at least one key
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - keys: []
    uniform: [0.5, 1.5]
