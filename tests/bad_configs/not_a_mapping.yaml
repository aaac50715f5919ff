# expect: :2: expected a mapping of sections
- just
- a list
