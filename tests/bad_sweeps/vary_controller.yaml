# Each draw runs every controller of the sweep's list: a drawn controller would be replaced.
# expect: vary_controller.yaml:7: vary[0].key: 'controller' is the sweep's controllers: list
base: ../../configs/paper/sine.yaml
draws: 2
controllers: [hsmc, ahftsmc]
vary:
  - key: controller
    choice: [hsmc, kanayama]
