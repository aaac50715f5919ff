# expect: :4: reference.amplitude: unknown key
reference:
  type: line
  amplitude: 0.3
