# expect: :5: controllers.hsmc.bogus: unknown key
controllers:
  hsmc:
    c1: 3
    bogus: 1
