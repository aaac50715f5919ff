# A vary item whose key is empty would vary nothing: N identical draws.
# expect: empty_key.yaml:6: vary[0].key: the key is empty
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - key: ""
    uniform: [0.5, 1.5]
