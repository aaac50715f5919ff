# expect: :3: guidance.lateral_gain: expected a number
guidance:
  lateral_gain: strong
