# expect: :3: observer.substeps: expected a whole number
observer:
  substeps: 2.5
