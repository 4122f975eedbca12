"""Column layouts of the kernels' vectors, and the status codes they return.

The Python API (:mod:`rftcore.api.packing`) fills these vectors and reads the
result rows by these names; the kernels index them by the same names.  Status
codes are the values of :class:`rftcore.model.status.Status` (a test checks
they agree): kernels may not import the model layer.
"""

# Layout of the per-point parameter vector passed to the kernels (``params``, float64[N_PARAMS]).
P_OMEGA = 0  # rad/s, clockwise positive
P_MASS = 1  # kg, inertial mass
P_GRAVITY = 2  # m/s^2
P_WIDTH = 3  # m, out-of-plane width D
P_DRAWBAR = 4  # N, opposing +x motion (eq. 1.16)
P_SPRING_MASS = 5  # kg, the rig spring's lift expressed as mass (A.2: Fspring * g)
P_SMOOTHING = 6  # m/s, ramp width of the solid-wheel contact rule (0 = thesis' step)
P_DIRECTION_SMOOTHING = 7  # m/s, regularises the force direction at zero velocity (0 = thesis)
# Dynamic RFT (Agarwal, Karsai, Goldman & Kamrin, Sci. Adv. 7 eabe0631 (2021), eq. 4); both 0: quasi-static RFT.
P_DRFT_INERTIA = 8  # kg/m^3, lambda rho of the inertial term lambda rho v_n^2 (0: off)
P_DRFT_SURFACE_DROP = 9  # psi factor of the rear free-surface drop dh = psi r (r omega^2 / g) (0: off; 1: the paper's)
P_DRFT_RADIUS = 10  # m, r of dh: the wheel's outer radius
N_PARAMS = 11

# Solver settings vector layout (``solver_row``, float64[N_SOLVER]; ``solver_rows`` in batch.run_points).
S_T_END = 0  # s, end of the integration (it starts at t = 0)
S_RTOL = 1  # relative tolerance (ode45's RelTol)
S_ATOL = 2  # absolute tolerance, in each state component's unit (ode45's AbsTol)
S_MAX_STEP = 3  # s; <= 0: MATLAB's default 0.1 * |t_end - t0|
S_REFINE = 4  # output points per step (MATLAB default 4)
S_MAX_STEPS = 5  # budget of attempted steps
S_Z_FLOOR = 6  # the axle below this height (m) ends the run as SANK
S_STOP_AFTER = 7  # stop once this many lin markers are found (0: never)
S_MIN_PERIOD = 8  # s, a crossing closer than this to the previous accepted one is chatter (0: keep all, inf: drop all)
S_V_LIMIT = 9  # m/s, an axle speed above this ends the run as RUNAWAY (0: no limit)
S_THESIS_T_END = 10  # s, the thesis window's markers must lie before this (0: no limit)
S_TRANSIENT_RTOL = 11  # relative tolerance of the thesis window against the settled average (0: no check)
S_RUN_T_END = 12  # s, batch.run_points integrates to this when it is later than S_T_END (thesis mode: its check)
# Early stop (issue 22): a point stops as soon as every value it stores is determined (integrator.integrate).
S_STOP_EARLY = 13  # 1: batch.run_points fills the S_STOP_* columns below from its arguments; 0: run to t_end
S_STOP_PERIODS = 14  # K: stop once the ev-marker periodicity check over K intervals passes (0: never)
S_STOP_RTOL = 15  # that check's relative tolerance (steady_rtol)
S_STOP_V_FLOOR = 16  # m/s, its floor on |v|
S_STOP_P_FLOOR = 17  # W, its floor on |P|
S_STOP_CROSSING = 18  # lin markers the thesis window needs (crossing V) before a stop, unless t > S_THESIS_T_END > 0
S_STOP_THESIS_FIRST = 19  # thesis mode: the window's first lin marker U (its averages are stored); 0: exact mode
N_SOLVER = 20

# Marker columns (rows of the lin / ev ring buffers, float64[n_max, N_MARKER]).
M_T = 0  # s, time of the upward v_z crossing
M_X = 1  # m, axle x there
M_E = 2  # J, energy dissipated up to there
M_IZ = 3  # m s, integral of the axle height from t = 0
M_IDEPTH = 4  # m s, integral of the depth of the lowest body point from t = 0
N_MARKER = 5

# Time markers: the same columns, recorded where the output stream passes these fractions of t_end (a float64[
# N_TIME_MARKS, N_MARKER] array, NaN rows where the run stopped first).  The settled average compares the mean
# over the last quarter of the run with the quarter before (rftcore.kernels.steady.settled_average).
TIME_MARK_FRACTIONS = (0.5, 0.75, 1.0)
N_TIME_MARKS = 3
# A run that can have no period markers (S_MIN_PERIOD inf: a smooth wheel) may stop early at these fractions c of
# t_end when the settled check over [c/2, 3c/4] and [3c/4, c] passes; the time markers are then those of c.
SETTLED_STOP_FRACTIONS = (0.25, 0.5)

# Result row of batch.run_points, one per point (``out``, float64[n, N_OUT]; NaN where not defined).
O_STATUS = 0  # status code (below)
O_V_AVG = 1  # m/s, mean forward axle speed over the window
O_POWER_AVG = 2  # W, mean power dissipated over the window
O_AXLE_Z = 3  # m, mean axle height over the window
O_SINKAGE = 4  # m, mean depth of the lowest body point over the window
O_T_FIRST = 5  # s, window start
O_T_LAST = 6  # s, window end
O_V_SPREAD = 7  # m/s, max - min of the single-interval speeds in the window
O_POWER_SPREAD = 8  # W, the same for the power
O_V_DRIFT = 9  # m/s, exact mode: last window minus the one before; thesis mode: thesis window minus settled
O_POWER_DRIFT = 10  # W, the same for the power
O_N_MARKERS = 11  # markers found (lin in thesis mode, ev in exact mode)
O_N_STEPS = 12  # steps attempted
O_N_RHS = 13  # right-hand-side evaluations
O_T_REACHED = 14  # s, time the integration reached
# The thesis' crossing-3..6 average, also taken from exact-mode runs (same steps up to the 6th crossing).
O_THESIS_STATUS = 15  # status code of that window
O_THESIS_V = 16  # m/s
O_THESIS_POWER = 17  # W
N_OUT = 18

# Averaging modes (rftcore.api.packing.AVERAGING_MODES).
MODE_THESIS = 0
MODE_EXACT = 1

# Status codes (rftcore.model.status.Status values).
OK = 0
NO_STEADY_STATE = 1
TOO_FEW_CROSSINGS = 2
SANK = 3
STEP_UNDERFLOW = 4
STEP_BUDGET = 5
NON_FINITE = 6
TRANSIENT = 7
RUNAWAY = 8
