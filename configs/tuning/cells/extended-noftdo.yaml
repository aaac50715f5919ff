# Interim: the gains of the previous tuning (random search on configs/paper/*.yaml, whole-run
# RMSE x + y + theta), until tools/tune.py writes this file from the new protocol
# (configs/TUNING.md). Factorial cell: structure extended, FTDO off.
# An overlay: wmr compare configs/suites/test/*.yaml --overlay THIS_FILE
guidance: {lateral_gain: 2.0}
controllers:
  ahftsmc: {c1: 1.104, c4: 0.5634, kx: 0.5015, ky: 1.948, second_layer: {k1_s1: 5.07, k2_s1: 0.3751, heading_aligned: true}, c7: 15.7, c9: 2.732, k1_s2: 10.33, k_theta: 0.7497, adaptation: {rate: 0.3731}, use_observer: false}
  hfsmac: {lp_x: 5.694, li_x: 3.124, lp_y: 2.675, li_y: 0.3428, second_layer: {k1_s1: 0.6109, k2_s1: 1.141, heading_aligned: true}, lp_t: 11.65, li_t: 4.374, k1_s2: 12.84, k2_s2: 1.651, gamma: 4.053, leak: 0.006984, use_observer: false}
  abhsmc: {c1: 3.628, c4: 3.185, second_layer: {k1_s1: 1.007, k2_s1: 0.1494, heading_aligned: true}, cb1: 10.84, cb2: 7.052, ks: 0.5732, gamma: 5.608, gamma_b: 1.324, use_observer: false}
  hsmc: {c1: 1.525, c4: 6.709, second_layer: {k1_s1: 5.985, k2_s1: 0.8004, heading_aligned: true}, c7: 12.08, k1_s2: 13.0, k_theta: 1.306, use_observer: false}
  kanayama: {kx: 2.862, ky: 36.22, kth: 33.6, k4: 21.88, k5: 26.12, kc: 2.099, use_observer: false}
