# expect: :3: reference.type: expected one of line, sine
reference:
  type: spiral
