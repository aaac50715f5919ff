# expect: :3: observer.substeps: expected a decimal whole number, got '0x1F'
observer:
  substeps: 0x1F
