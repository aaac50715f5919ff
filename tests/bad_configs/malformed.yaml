# expect: malformed YAML
robot:
  mass: [9, 10
