# A sweep file whose document is not a mapping (found by the sweep fuzzer: it crashed the loader).
# expect: not_a_mapping.yaml:3: (document): expected a mapping of keys
just a scalar
