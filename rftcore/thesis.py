"""Every number the thesis states that a study reproduces, in one place (SI; angles in degrees as printed)."""

# Table 2.1: length L (m) -> (bend angle of maximum velocity, of maximum power), degrees; mass 68 kg
TABLE_2_1 = {
    0.25: (158.91, 224.57),
    0.35: (158.48, 219.13),
    0.5: (161.25, 233.75),
    0.65: (160.22, 237.17),
    0.75: (162.39, 237.61),
    1.0: (163.70, 237.61),
}
TABLE_2_1_OVERALL = (160.83, 231.64)
# Table 2.2: mass (kg) -> (max-velocity angle, max-power angle), degrees; L = 0.5 m
TABLE_2_2 = {68.0: (160.87, 235.0), 100.0: (158.48, 221.74), 150.0: (157.17, 219.13), 200.0: (157.39, 223.26)}
TABLE_2_2_OVERALL = (158.48, 224.78)
# Section 2.1.1: the tangency optima "occur around 86 deg"
FOUR_SPOKE_TANGENCY_DEG = 86.0
# Section 2.1.4: maximum-velocity and maximum-power designs
FOUR_SPOKE_MAX_VELOCITY_DEG = 160.0
FOUR_SPOKE_MAX_POWER_DEG = 230.0
# Section 2.2.1: chi of minimum velocity and of maximum power at high and low rotation rates
SUPERBALL_HIGH_OMEGA = {"min_velocity_chi": 1.1, "max_power_chi": 0.7}
SUPERBALL_LOW_OMEGA = {"min_velocity_chi": 0.3, "max_power_chi": 0.9}
# Table 2.4: (v_avg m/s, P_avg W)
TABLE_2_4 = {"mars": (0.07331, 7.91), "earth": (0.26655, 608.64), "expected_earth": (0.26655, 608.59)}
# Section 2.4: optimum curve width and vertex depth (fractions of H), pulled-triangle optimum depth fraction
VARIATIONAL_WIDTH_FRACTION = 0.15
VARIATIONAL_VERTEX_FRACTION = 0.40
PULLED_TRIANGLE_OPTIMUM_FRACTION = 0.3
# Section 2.4.3: triangle wheel depths (m) of minimum velocity and maximum power
TRIANGLE_WHEEL_MIN_VELOCITY_DEPTH = 0.35
TRIANGLE_WHEEL_MAX_POWER_DEPTH = 0.40
