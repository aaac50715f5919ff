# A controllers.* key that no controller has.
# expect: wildcard_no_match.yaml:6: vary[0].key: 'controllers.*.no_such_gain' matches no controller
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - key: controllers.*.no_such_gain
    uniform: [1, 2]
