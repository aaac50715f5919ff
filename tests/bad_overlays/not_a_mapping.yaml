# expect: :2: an overlay is a mapping of sections
- {controllers: {hsmc: {c1: 3}}}
