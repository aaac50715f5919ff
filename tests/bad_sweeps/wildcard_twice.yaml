# An expanded key also listed explicitly: the two would draw it twice per draw.
# expect: wildcard_twice.yaml:8: vary[1].key: 'controllers.hsmc.switching.type' is reached twice (first by vary[0].key)
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - key: controllers.*.switching.type
    choice: [tanh, sign]
  - key: controllers.hsmc.switching.type
    choice: [sign]
