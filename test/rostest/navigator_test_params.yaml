# osmag_navigator parameters of the navigator rostests: the defaults of config/osmag_navigator.yaml, faster (the
# kinematic base has no dynamics) so that each test stays well under a minute.
render_self: true
level: "1"
max_vel_x: 1.2
max_rot_vel: 2.5
lookahead: 0.7
slow_down_distance: 0.6
controller_frequency: 20.0
blocked_timeout: 2.0
sensor_rate: 0.0           # every test cloud is integrated
