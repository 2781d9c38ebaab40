"""Row layout of the packed struct-of-arrays (shared by Python code and the compiled kernels).

``SimState.data`` has one row per dynamic field (``F``) and ``ShipParams.common`` one row per
model-independent static parameter (``C``); ``Controls`` pack into rows ``K``. Kernels import the
module-level constants; Python code uses the namespaces ``F``, ``C`` and ``K``.
"""

from __future__ import annotations

# --- dynamic fields: SimState.data rows ------------------------------------------------------
X = 0  # north position [m]
Y = 1  # east position [m]
PSI = 2  # heading [rad], clockwise from north
U = 3  # surge [m/s]
V = 4  # sway [m/s]
R = 5  # yaw rate [rad/s]
DELTA = 6  # rudder angle [rad]
N = 7  # propeller revolutions [rev/s]
RUDDER_ORDER = 8  # standing rudder order [rad]
N_ORDER = 9  # standing revolutions order [rev/s]
HEADING_ORDER = 10  # heading set-point [rad], NaN = none (rudder order rules)
SPEED_ORDER = 11  # speed set-point [m/s], NaN = none (revolutions order rules)
HEADING_INT = 12  # integral of the heading error [rad s]
STATUS = 13  # ShipStatus code (0 sailing, 1 arrived, 2 collided), stored as float
AUTOPILOT = 14  # 1.0 when the autopilot steers the ship, else 0.0
WAYPOINT = 15  # index of the route point the ship is heading for, stored as float
N_FIELDS = 16

# --- static parameters: ShipParams.table rows (common, then the model's coefficients) ----------------------------------------
LENGTH = 0  # length overall [m]
WIDTH = 1  # breadth [m]
MASS = 2  # displacement mass [kg]
RUDDER_MAX = 3  # rudder limit [rad]
RUDDER_RATE = 4  # rudder rate [rad/s]
N_MAX = 5  # max revolutions ahead [rev/s]
N_MIN = 6  # max revolutions astern [rev/s] (negative)
N_RATE = 7  # revolutions rate [rev/s^2]
U_MAX = 8  # speed limit ahead [m/s]
U_MIN = 9  # speed limit astern [m/s] (<= 0)
ARRIVAL_RADIUS = 10  # distance to a route point that counts as reached [m]
MAX_SUBSTEP = 11  # longest stable/accurate integration sub-step [s]
NOMOTO_K = 12  # Nomoto gain K at the reference speed [1/s]
NOMOTO_T = 13  # Nomoto time constant T at the reference speed [s]
U_REF = 14  # reference speed of K and T [m/s]
K_EXP = 15  # K scales as (u/u_ref)**K_EXP
T_EXP = 16  # T scales as (u/u_ref)**T_EXP
N_PER_U = 17  # steady revolutions per unit of speed [rev/s per m/s] (speed feed-forward)
BOW = 18  # distance from the position reference point forward to the bow [m]
LOOKAHEAD = 19  # line-of-sight look-ahead distance of the autopilot [m]
SCENARIO = 20  # scenario index of the ship (float)
N_ROUTE = 21  # number of valid route points (float); 0 = no destination
MODEL_KIND = 22  # compiled-model id (see shiplab.physics.models); -1 = a model stepped from Python
COLLISION_DISTANCE = 23  # hulls of the ship's scenario closer than this collide [m] (0: touch)
COEF0 = 24  # first row of the model's coefficient block
N_COEF = 48  # rows reserved for model coefficients
N_COMMON = COEF0 + N_COEF

# --- controls: Controls.pack() rows ------------------------------------------------------------
K_RUDDER = 0  # rudder order [rad]
K_N = 1  # revolutions order [rev/s]
K_HEADING = 2  # heading set-point [rad]
K_SPEED = 3  # speed set-point [m/s]
K_AUTOPILOT = 4  # 1 = autopilot on, 0 = off
N_CONTROLS = 5

# --- status codes (ShipStatus) -----------------------------------------------------------------
SAILING = 0
ARRIVED = 1
COLLIDED = 2


class F:
    """Rows of ``SimState.data``."""

    X = X
    Y = Y
    PSI = PSI
    U = U
    V = V
    R = R
    DELTA = DELTA
    N = N
    RUDDER_ORDER = RUDDER_ORDER
    N_ORDER = N_ORDER
    HEADING_ORDER = HEADING_ORDER
    SPEED_ORDER = SPEED_ORDER
    HEADING_INT = HEADING_INT
    STATUS = STATUS
    AUTOPILOT = AUTOPILOT
    WAYPOINT = WAYPOINT
    COUNT = N_FIELDS


class C:
    """Rows of ``ShipParams.common``."""

    LENGTH = LENGTH
    WIDTH = WIDTH
    MASS = MASS
    RUDDER_MAX = RUDDER_MAX
    RUDDER_RATE = RUDDER_RATE
    N_MAX = N_MAX
    N_MIN = N_MIN
    N_RATE = N_RATE
    U_MAX = U_MAX
    U_MIN = U_MIN
    ARRIVAL_RADIUS = ARRIVAL_RADIUS
    MAX_SUBSTEP = MAX_SUBSTEP
    NOMOTO_K = NOMOTO_K
    NOMOTO_T = NOMOTO_T
    U_REF = U_REF
    K_EXP = K_EXP
    T_EXP = T_EXP
    N_PER_U = N_PER_U
    BOW = BOW
    LOOKAHEAD = LOOKAHEAD
    SCENARIO = SCENARIO
    N_ROUTE = N_ROUTE
    MODEL_KIND = MODEL_KIND
    COLLISION_DISTANCE = COLLISION_DISTANCE
    COEF0 = COEF0
    N_COEF = N_COEF
    COUNT = N_COMMON


class K:
    """Rows of a packed ``Controls`` array."""

    RUDDER = K_RUDDER
    N = K_N
    HEADING = K_HEADING
    SPEED = K_SPEED
    AUTOPILOT = K_AUTOPILOT
    COUNT = N_CONTROLS
