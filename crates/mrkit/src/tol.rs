//! Named tolerances. Each says why it has its value.

/// Below this rotation angle (rad) the closed forms of exp/log switch to Taylor series.
/// sin(θ)/θ and 2 sin²(θ/2)/θ² are accurate to rounding for every θ > 0, so only θ = 0 itself and
/// angles whose square underflows need the series; 1e-8 keeps the truncation error below 1e-32.
pub const TAYLOR_ANGLE: f64 = 1e-8;

/// Below this angle the cubic-order coefficients (θ - sin θ)/θ³ and (1 - (θ/2)cot(θ/2))/θ² lose
/// digits to cancellation; their Taylor series to θ⁴ are exact to 1e-19 there.
pub const TAYLOR_ANGLE_CUBIC: f64 = 1e-2;

/// Membership tolerance for SO(3)/SE(3) used by the reference library (`TestIfSO3`: ‖RᵀR − I‖_F
/// < 1e-3). Inputs that must be rotations are rejected beyond it, matching the reference.
pub const GROUP_MEMBERSHIP: f64 = 1e-3;

/// The reference library's `NearZero` threshold. Used only where the drop-in must reproduce the
/// reference bit for bit (for example its `Normalize` and IK stopping tests).
pub const MR_NEAR_ZERO: f64 = 1e-6;
