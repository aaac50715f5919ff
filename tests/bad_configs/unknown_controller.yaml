# expect: :2: controller: unknown controller
controller: pid
