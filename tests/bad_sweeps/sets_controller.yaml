# A fixed override of the controller would be replaced by each run's controller.
# expect: sets_controller.yaml:6: sets[1]: 'controller' is the sweep's controllers: list
base: ../../configs/paper/sine.yaml
draws: 2
sets: [time.duration=2,
       controller=hsmc]
