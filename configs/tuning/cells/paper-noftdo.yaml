# Interim: the gains of the previous tuning (random search on configs/paper/*.yaml, whole-run
# RMSE x + y + theta), until tools/tune.py writes this file from the new protocol
# (configs/TUNING.md). Factorial cell: structure paper, FTDO off.
# An overlay: wmr compare configs/suites/test/*.yaml --overlay THIS_FILE
guidance: {lateral_gain: 0.0}
controllers:
  ahftsmc: {c1: 2.732, c4: 1.781, kx: 0.1351, ky: 0.2363, second_layer: {k1_s1: 0.8172, k2_s1: 0.6319, heading_aligned: false}, c7: 10.88, c9: 2.745, k1_s2: 9.116, k_theta: 1.202, adaptation: {rate: 0.2537}, use_observer: false}
  hfsmac: {lp_x: 2.078, li_x: 3.506, lp_y: 2.481, li_y: 0.8929, second_layer: {k1_s1: 1.055, k2_s1: 0.5712, heading_aligned: false}, lp_t: 14.21, li_t: 1.016, k1_s2: 8.782, k2_s2: 1.216, gamma: 5.835, leak: 0.01948, use_observer: false}
  abhsmc: {c1: 3.628, c4: 3.185, second_layer: {k1_s1: 1.007, k2_s1: 0.1494, heading_aligned: false}, cb1: 10.84, cb2: 7.052, ks: 0.5732, gamma: 5.608, gamma_b: 1.324, use_observer: false}
  hsmc: {c1: 7.907, c4: 2.295, second_layer: {k1_s1: 2.201, k2_s1: 0.3269, heading_aligned: false}, c7: 13.78, k1_s2: 14.71, k_theta: 0.1664, use_observer: false}
  kanayama: {kx: 2.862, ky: 36.22, kth: 33.6, k4: 21.88, k5: 26.12, kc: 2.099, use_observer: false}
