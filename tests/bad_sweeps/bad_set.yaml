# A fixed override that does not validate is the sweep file's, at its line (not a bare --set).
# expect: bad_set.yaml:7: time.duration: sets[1] (time.duration=abc): expected a number, got 'abc'
base: ../../configs/paper/sine.yaml
draws: 2
sets:
  - time.log_period=0.01
  - time.duration=abc
