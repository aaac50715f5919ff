# A vary item that is not a mapping, before one that is (found by the sweep fuzzer: the loader
# threw a raw yaml-cpp error).
# expect: vary_item_scalar.yaml:6: vary[0]: expected a mapping of keys
base: ../../configs/paper/sine.yaml
vary:
  - mass
  - {key: robot.mass, uniform: [1, 2]}
