# Interim: the gains of the previous tuning (random search on configs/paper/*.yaml, whole-run
# RMSE x + y + theta), until tools/tune.py writes this file from the new protocol
# (configs/TUNING.md). Factorial cell: structure extended, FTDO on.
# An overlay: wmr compare configs/suites/test/*.yaml --overlay THIS_FILE
guidance: {lateral_gain: 2.0}
controllers:
  ahftsmc: {c1: 1.104, c4: 0.5634, kx: 0.5015, ky: 1.948, second_layer: {k1_s1: 5.07, k2_s1: 0.3751, heading_aligned: true}, c7: 15.7, c9: 2.732, k1_s2: 10.33, k_theta: 0.7497, adaptation: {rate: 0.3731}, use_observer: true}
  hfsmac: {lp_x: 6.292, li_x: 3.679, lp_y: 7.357, li_y: 0.3404, second_layer: {k1_s1: 0.908, k2_s1: 0.6931, heading_aligned: true}, lp_t: 15.13, li_t: 4.505, k1_s2: 6.74, k2_s2: 0.7831, gamma: 1.026, leak: 0.01122, use_observer: true}
  abhsmc: {c1: 5.099, c4: 2.339, second_layer: {k1_s1: 2.967, k2_s1: 0.2093, heading_aligned: true}, cb1: 11.75, cb2: 8.138, ks: 0.1748, gamma: 3.144, gamma_b: 0.924, use_observer: true}
  hsmc: {c1: 1.525, c4: 6.709, second_layer: {k1_s1: 5.985, k2_s1: 0.8004, heading_aligned: true}, c7: 12.08, k1_s2: 13.0, k_theta: 1.306, use_observer: true}
  kanayama: {kx: 2.862, ky: 36.22, kth: 33.6, k4: 21.88, k5: 26.12, kc: 2.099, use_observer: true}
