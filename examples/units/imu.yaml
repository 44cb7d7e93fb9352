# A Kalibr imu.yaml (its format: continuous-time densities and random walks).
# The figures are the ADIS16448 example of Kalibr's wiki page "IMU Noise Model".
rostopic: /imu0
update_rate: 200.0
accelerometer_noise_density: 1.86e-03
accelerometer_random_walk: 4.33e-04
gyroscope_noise_density: 1.87e-04
gyroscope_random_walk: 2.66e-05
