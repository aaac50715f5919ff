# expect: :4: controllers.hsmc.c1: must be > 0
controllers:
  hsmc:
    c1: -3
