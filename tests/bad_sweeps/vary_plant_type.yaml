# Each draw runs on every plant of the sweep's list: a drawn plant would be replaced.
# expect: vary_plant_type.yaml:7: vary[0].keys[1]: 'plant.type' is the sweep's plants: list
base: ../../configs/paper/sine.yaml
draws: 2
vary:
  - keys: [uncertainty.mass_scale,
           plant.type]
    choice: [1, 2]
