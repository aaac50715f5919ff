# '*' below the controller segment: only the controller may be any.
# expect: wildcard_segment.yaml:7: vary[0].keys[1]: 'controllers.hsmc.switching.*': '*' may stand only for the whole controller segment
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - keys: [controllers.*.switching.type,
           controllers.hsmc.switching.*]
    choice: [tanh, sign]
