# expect: :2: name: must not contain '/'
name: ../../etc
