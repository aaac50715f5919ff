# expect: :2: controllers.hsmc: expected a mapping
controllers: {hsmc: 3}
