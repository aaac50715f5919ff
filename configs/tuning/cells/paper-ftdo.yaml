# Interim: the gains of the previous tuning (random search on configs/paper/*.yaml, whole-run
# RMSE x + y + theta), until tools/tune.py writes this file from the new protocol
# (configs/TUNING.md). Factorial cell: structure paper, FTDO on.
# An overlay: wmr compare configs/suites/test/*.yaml --overlay THIS_FILE
guidance: {lateral_gain: 0.0}
controllers:
  ahftsmc: {c1: 2.468, c4: 1.218, kx: 0.7189, ky: 0.1471, second_layer: {k1_s1: 1.144, k2_s1: 1.83, heading_aligned: false}, c7: 11.33, c9: 0.7015, k1_s2: 10.81, k_theta: 0.2955, adaptation: {rate: 1.69}, use_observer: true}
  hfsmac: {lp_x: 5.694, li_x: 3.124, lp_y: 2.675, li_y: 0.3428, second_layer: {k1_s1: 0.6109, k2_s1: 1.141, heading_aligned: false}, lp_t: 11.65, li_t: 4.374, k1_s2: 12.84, k2_s2: 1.651, gamma: 4.053, leak: 0.006984, use_observer: true}
  abhsmc: {c1: 3.628, c4: 3.185, second_layer: {k1_s1: 1.007, k2_s1: 0.1494, heading_aligned: false}, cb1: 10.84, cb2: 7.052, ks: 0.5732, gamma: 5.608, gamma_b: 1.324, use_observer: true}
  hsmc: {c1: 7.907, c4: 2.295, second_layer: {k1_s1: 2.201, k2_s1: 0.3269, heading_aligned: false}, c7: 13.78, k1_s2: 14.71, k_theta: 0.1664, use_observer: true}
  kanayama: {kx: 4.395, ky: 43.88, kth: 19.82, k4: 6.813, k5: 34.09, kc: 1.489, use_observer: true}
