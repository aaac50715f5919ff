# expect: :2: name: must not be empty
name: ""
