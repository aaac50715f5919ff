# expect: :6: controllers.ahftsmc.beta_x: must be > 0.0 and < 1.0
controller: ahftsmc
controllers:
  ahftsmc:
    alpha_x: 2.1
    beta_x: 1.2
