disturbances:
  - {axis: x, start: 1, type: constant, value: 1}
#set disturbances.99999999999999999999999.start=6
#set time.duration.=5
#set .x=1
#set a..b=1
