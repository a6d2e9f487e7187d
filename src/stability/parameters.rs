//! The operating-point and friction parameters in one table: for each its command-line and
//! sweep name, CSV column, FMU variable, symbol, units, bounds, default, help and what a
//! change costs. The operating point's validation ([`super::OperatingPoint::validate`]), the
//! sweep's names, columns, help and value checks (src/sweep/spec.rs), the FMU's input rows
//! (fmu/src/variables.rs), the `stability` flags (src/cli/operating_point_args.rs) and
//! docs/parameters.md ([`markdown_table`]) are made from it.
//!
//! The track and solver parameters of the sweep (KRV, …, f-extract-hz) stay in
//! src/sweep/spec.rs and fmu/src/variables.rs: they are configuration fields
//! (`StabilityConfig`), not operating-point inputs.

/// What changing a parameter costs a prepared analysis ([`super::PreparedAnalysis`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cost {
    /// Only the friction state: the prepared real modes are re-used as they are.
    FrictionState,
    /// The normal force: the Hertz springs change (a low-rank update on the prepared modes).
    NormalForce,
    /// The contact geometry: re-used while the contact stays on its prepared mesh nodes,
    /// else a new model.
    Contact,
    /// Nothing of the model: only the corrugation wavelength v/f.
    Wavelength,
}

impl Cost {
    /// The docs' wording.
    pub fn describe(self) -> &'static str {
        match self {
            Cost::FrictionState => "friction state (prepared modes re-used)",
            Cost::NormalForce => "normal force (Hertz springs updated on the prepared modes)",
            Cost::Contact => "contact (re-used on the prepared contact nodes, else a new model)",
            Cost::Wavelength => "wavelength only",
        }
    }
}

/// The values a parameter may take, in its edge unit ([`Parameter::unit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// [min, max].
    Closed(f64, f64),
    /// (min, max].
    LeftOpen(f64, f64),
    /// ≥ 0.
    NonNegative,
    /// > 0.
    Positive,
    /// +1 or −1.
    Sign,
}

impl Range {
    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(self, v: f64) -> bool {
        match self {
            Range::Closed(a, b) => (a..=b).contains(&v),
            Range::LeftOpen(a, b) => v > a && v <= b,
            Range::NonNegative => v >= 0.0,
            Range::Positive => v > 0.0,
            Range::Sign => v == 1.0 || v == -1.0,
        }
    }

    /// "[0, 75]", "≥ 0" and the like, for tables.
    pub fn notation(self) -> String {
        match self {
            Range::Closed(a, b) => format!("[{a}, {b}]"),
            Range::LeftOpen(a, b) => format!("({a}, {b}]"),
            Range::NonNegative => "≥ 0".into(),
            Range::Positive => "> 0".into(),
            Range::Sign => "+1 or −1".into(),
        }
    }

    /// "must lie in 0–75" and the like.
    pub fn describe(self) -> String {
        match self {
            Range::Closed(a, b) => format!("must lie in {a}–{b}"),
            Range::LeftOpen(a, b) => format!("must lie in ({a}, {b}]"),
            Range::NonNegative => "must be ≥ 0".into(),
            Range::Positive => "must be > 0".into(),
            Range::Sign => "must be +1 or -1".into(),
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// Command-line flag (without `--`) and sweep name.
    pub name: &'static str,
    /// Sweep CSV column.
    pub column: &'static str,
    /// FMU variable (`None`: not an FMU variable).
    pub fmu: Option<&'static str>,
    /// Symbol.
    pub symbol: &'static str,
    /// Unit of the flag and the sweep value.
    pub unit: &'static str,
    /// Unit of the FMU variable.
    pub fmu_unit: Option<&'static str>,
    /// The values it may take, in `unit`.
    pub range: Range,
    /// Default of the `stability` flag (`None`: absent by default).
    pub default: Option<f64>,
    /// One-line help (sweep and docs).
    pub help: &'static str,
    /// The FMU variable's description.
    pub fmu_help: &'static str,
    /// What a change costs.
    pub cost: Cost,
}

/// Largest contact angle δ (deg): beyond it the rail head's slope has no contact point on the
/// built-in profiles and the Hertz curvature A = ½ cos δ / r degenerates.
pub const CONTACT_ANGLE_MAX_DEG: f64 = 75.0;

/// Largest traction angle α (deg): 0 lateral … 90 longitudinal creep force.
pub const TRACTION_ANGLE_MAX_DEG: f64 = 90.0;

/// The saturation s = |F|/(μN) lies in (0, 1]: 1 saturated; 0 (no creep force at all) is
/// left out, since the friction coupling s μ k_n then vanishes, which μ = 0 already says.
pub const SATURATION: Range = Range::LeftOpen(0.0, 1.0);

/// Largest |wheel contact position| (m) from the tread datum.
pub const WHEEL_POSITION_MAX_M: f64 = 0.08;

#[allow(clippy::too_many_arguments)]
const fn row(
    name: &'static str,
    column: &'static str,
    fmu: Option<&'static str>,
    symbol: &'static str,
    units: (&'static str, Option<&'static str>),
    range: Range,
    default: Option<f64>,
    help: (&'static str, &'static str),
    cost: Cost,
) -> Parameter {
    Parameter {
        name,
        column,
        fmu,
        symbol,
        unit: units.0,
        fmu_unit: units.1,
        range,
        default,
        help: help.0,
        fmu_help: help.1,
        cost,
    }
}

/// Vehicle speed.
pub const SPEED: Parameter = row(
    "speed-kmh",
    "speed_kmh",
    Some("speed"),
    "v",
    ("km/h", Some("m/s")),
    Range::NonNegative,
    Some(70.0),
    (
        "vehicle speed (km/h): the corrugation wavelength v/f (in a sweep with --from-curve also the curve's speed)",
        "Vehicle speed (enters only the corrugation wavelengths v/f)",
    ),
    Cost::Wavelength,
);
/// Contact angle, high wheel.
pub const CONTACT_ANGLE_HIGH: Parameter = row(
    "contact-angle-high-deg",
    "contact_angle_high_deg",
    Some("contactAngleHigh"),
    "δ_h",
    ("deg", Some("deg")),
    Range::Closed(0.0, CONTACT_ANGLE_MAX_DEG),
    Some(37.02),
    (
        "contact angle of the high wheel (deg, 0–75)",
        "Contact angle δ of the high wheel (toward its flange side)",
    ),
    Cost::Contact,
);
/// Contact angle, low wheel.
pub const CONTACT_ANGLE_LOW: Parameter = row(
    "contact-angle-low-deg",
    "contact_angle_low_deg",
    Some("contactAngleLow"),
    "δ_l",
    ("deg", Some("deg")),
    Range::Closed(0.0, CONTACT_ANGLE_MAX_DEG),
    Some(1.53),
    (
        "contact angle of the low wheel (deg, 0–75)",
        "Contact angle δ of the low wheel (toward its flange side)",
    ),
    Cost::Contact,
);
/// Traction angle of both wheels.
pub const TRACTION_ANGLE: Parameter = row(
    "traction-angle-deg",
    "traction_angle_deg",
    None,
    "α",
    ("deg", None),
    Range::Closed(0.0, TRACTION_ANGLE_MAX_DEG),
    Some(0.0),
    (
        "traction angle of both wheels (deg, 0 lateral … 90 longitudinal)",
        "",
    ),
    Cost::FrictionState,
);
/// Traction angle, high wheel.
pub const TRACTION_ANGLE_HIGH: Parameter = row(
    "traction-angle-high-deg",
    "traction_angle_high_deg",
    Some("tractionAngleHigh"),
    "α_h",
    ("deg", Some("deg")),
    Range::Closed(0.0, TRACTION_ANGLE_MAX_DEG),
    None,
    (
        "traction angle of the high wheel (deg), over --traction-angle-deg",
        "Traction angle α of the high wheel's saturated creep force (0 lateral, 90 longitudinal)",
    ),
    Cost::FrictionState,
);
/// Traction angle, low wheel.
pub const TRACTION_ANGLE_LOW: Parameter = row(
    "traction-angle-low-deg",
    "traction_angle_low_deg",
    Some("tractionAngleLow"),
    "α_l",
    ("deg", Some("deg")),
    Range::Closed(0.0, TRACTION_ANGLE_MAX_DEG),
    None,
    (
        "traction angle of the low wheel (deg), over --traction-angle-deg",
        "Traction angle α of the low wheel's saturated creep force (0 lateral, 90 longitudinal)",
    ),
    Cost::FrictionState,
);
/// Lateral creep sign, high wheel.
pub const LATERAL_CREEP_SIGN_HIGH: Parameter = row("lateral-creep-sign-high", "lateral_creep_sign_high", Some("lateralCreepSignHigh"), "s_lat,h", ("±1", None), Range::Sign, Some(1.0), ("lateral creep sign on the high wheel (+1 toward the high rail, or -1)", "Lateral creep sign of the high wheel: +1 the creep force on the wheel points toward the high rail, -1 the reverse"), Cost::FrictionState);
/// Lateral creep sign, low wheel.
pub const LATERAL_CREEP_SIGN_LOW: Parameter = row("lateral-creep-sign-low", "lateral_creep_sign_low", Some("lateralCreepSignLow"), "s_lat,l", ("±1", None), Range::Sign, Some(1.0), ("lateral creep sign on the low wheel (+1 or -1)", "Lateral creep sign of the low wheel: +1 the creep force on the wheel points toward the high rail, -1 the reverse"), Cost::FrictionState);
/// Longitudinal creep sign, high wheel.
pub const LONGITUDINAL_CREEP_SIGN_HIGH: Parameter = row("longitudinal-creep-sign-high", "longitudinal_creep_sign_high", Some("longitudinalCreepSignHigh"), "s_lon,h", ("±1", None), Range::Sign, Some(1.0), ("longitudinal creep sign on the high wheel (+1 forward, or -1)", "Longitudinal creep sign of the high wheel (+1 along the direction of travel); matters only for α > 0"), Cost::FrictionState);
/// Longitudinal creep sign, low wheel.
pub const LONGITUDINAL_CREEP_SIGN_LOW: Parameter = row("longitudinal-creep-sign-low", "longitudinal_creep_sign_low", Some("longitudinalCreepSignLow"), "s_lon,l", ("±1", None), Range::Sign, Some(1.0), ("longitudinal creep sign on the low wheel (+1 or -1)", "Longitudinal creep sign of the low wheel (+1 along the direction of travel); matters only for α > 0"), Cost::FrictionState);
/// Saturation, high wheel.
pub const SATURATION_HIGH: Parameter = row(
    "saturation-high",
    "saturation_high",
    Some("saturationHigh"),
    "s_h",
    ("1", None),
    SATURATION,
    Some(1.0),
    (
        "saturation of the high wheel's creep force (0 < s ≤ 1)",
        "Creep saturation |F|/(μN) of the high wheel (1 = saturated)",
    ),
    Cost::FrictionState,
);
/// Saturation, low wheel.
pub const SATURATION_LOW: Parameter = row(
    "saturation-low",
    "saturation_low",
    Some("saturationLow"),
    "s_l",
    ("1", None),
    SATURATION,
    Some(1.0),
    (
        "saturation of the low wheel's creep force (0 < s ≤ 1)",
        "Creep saturation |F|/(μN) of the low wheel (1 = saturated)",
    ),
    Cost::FrictionState,
);
/// Normal force, high wheel.
pub const NORMAL_FORCE_HIGH: Parameter = row("normal-force-high-n", "normal_force_high_n", Some("normalForceHigh"), "N_h", ("N", Some("N")), Range::Positive, None, ("normal force on the high wheel (N); give both or neither (absent: from the wheelset's equilibrium)", "Normal force on the high (outer) wheel (default: wheelset equilibrium at the Fig. 4 point)"), Cost::NormalForce);
/// Normal force, low wheel.
pub const NORMAL_FORCE_LOW: Parameter = row(
    "normal-force-low-n",
    "normal_force_low_n",
    Some("normalForceLow"),
    "N_l",
    ("N", Some("N")),
    Range::Positive,
    None,
    (
        "normal force on the low wheel (N); give both or neither (absent: from the wheelset's equilibrium)",
        "Normal force on the low (inner) wheel (default: wheelset equilibrium at the Fig. 4 point)",
    ),
    Cost::NormalForce,
);
/// Friction coefficient of the stability model.
pub const MU: Parameter = row(
    "mu",
    "mu",
    Some("mu"),
    "μ",
    ("1", None),
    Range::NonNegative,
    None,
    (
        "friction coefficient of the stability model (over the configuration's mu)",
        "Friction coefficient μ (tunable: takes effect at the next fmi2DoStep)",
    ),
    Cost::FrictionState,
);
/// Contact position on the high wheel.
pub const WHEEL_POSITION_HIGH: Parameter = row("wheel-position-high-mm", "wheel_position_high_mm", Some("wheelPositionHigh"), "a_h", ("mm", Some("m")), Range::Closed(-WHEEL_POSITION_MAX_M * 1e3, WHEEL_POSITION_MAX_M * 1e3), None, ("the high wheel's contact on its profile (mm from the tread datum, toward the field side; absent: placed from both contact angles)", "The high wheel's contact on its profile, from the tread datum toward the field side (used when contactPositionsGiven = 1)"), Cost::Contact);
/// Contact position on the low wheel.
pub const WHEEL_POSITION_LOW: Parameter = row("wheel-position-low-mm", "wheel_position_low_mm", Some("wheelPositionLow"), "a_l", ("mm", Some("m")), Range::Closed(-WHEEL_POSITION_MAX_M * 1e3, WHEEL_POSITION_MAX_M * 1e3), None, ("the low wheel's contact on its profile (mm from the tread datum; absent: placed from both contact angles)", "The low wheel's contact on its profile, from the tread datum toward the field side (used when contactPositionsGiven = 1)"), Cost::Contact);

/// Every row.
pub const PARAMETERS: &[Parameter] = &[
    SPEED,
    CONTACT_ANGLE_HIGH,
    CONTACT_ANGLE_LOW,
    TRACTION_ANGLE,
    TRACTION_ANGLE_HIGH,
    TRACTION_ANGLE_LOW,
    LATERAL_CREEP_SIGN_HIGH,
    LATERAL_CREEP_SIGN_LOW,
    LONGITUDINAL_CREEP_SIGN_HIGH,
    LONGITUDINAL_CREEP_SIGN_LOW,
    SATURATION_HIGH,
    SATURATION_LOW,
    NORMAL_FORCE_HIGH,
    NORMAL_FORCE_LOW,
    MU,
    WHEEL_POSITION_HIGH,
    WHEEL_POSITION_LOW,
];

/// The rows of one wheel's inputs.
#[derive(Debug, Clone, Copy)]
pub struct WheelRows {
    /// Contact angle δ.
    pub contact_angle: &'static Parameter,
    /// The wheel's own traction angle α (over [`TRACTION_ANGLE`]).
    pub traction_angle: &'static Parameter,
    /// Lateral creep sign.
    pub lateral_creep_sign: &'static Parameter,
    /// Longitudinal creep sign.
    pub longitudinal_creep_sign: &'static Parameter,
    /// Saturation.
    pub saturation: &'static Parameter,
    /// Normal force.
    pub normal_force: &'static Parameter,
    /// Contact position on the wheel profile.
    pub wheel_position: &'static Parameter,
}

/// The rows of the `side` wheel.
pub fn wheel_rows(side: crate::wheelset::Side) -> WheelRows {
    use crate::wheelset::Side;
    match side {
        Side::High => WheelRows {
            contact_angle: &CONTACT_ANGLE_HIGH,
            traction_angle: &TRACTION_ANGLE_HIGH,
            lateral_creep_sign: &LATERAL_CREEP_SIGN_HIGH,
            longitudinal_creep_sign: &LONGITUDINAL_CREEP_SIGN_HIGH,
            saturation: &SATURATION_HIGH,
            normal_force: &NORMAL_FORCE_HIGH,
            wheel_position: &WHEEL_POSITION_HIGH,
        },
        Side::Low => WheelRows {
            contact_angle: &CONTACT_ANGLE_LOW,
            traction_angle: &TRACTION_ANGLE_LOW,
            lateral_creep_sign: &LATERAL_CREEP_SIGN_LOW,
            longitudinal_creep_sign: &LONGITUDINAL_CREEP_SIGN_LOW,
            saturation: &SATURATION_LOW,
            normal_force: &NORMAL_FORCE_LOW,
            wheel_position: &WHEEL_POSITION_LOW,
        },
    }
}

/// The row named `name` (command-line name).
pub fn by_name(name: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.name == name)
}

/// The row of FMU variable `fmu`.
pub fn by_fmu_name(fmu: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.fmu == Some(fmu))
}

/// The FMU variable name of a row that has one (a table row without one is a programming
/// error, caught by the tests).
pub fn fmu_name(p: &Parameter) -> &'static str {
    p.fmu.unwrap_or("")
}

/// docs/parameters.md's table (between its `parameters:begin` and `parameters:end` markers).
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| flag / sweep name | CSV column | FMU variable | symbol | unit (FMU) | range | default | what a change costs | meaning |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for p in PARAMETERS {
        let unit = match p.fmu_unit {
            Some(u) if u != p.unit => format!("{} ({u})", p.unit),
            _ => p.unit.to_string(),
        };
        out.push_str(&format!(
            "| `--{}` | `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            p.name,
            p.column,
            p.fmu.map_or("—".to_string(), |f| format!("`{f}`")),
            p.symbol,
            unit,
            p.range.notation(),
            p.default.map_or("—".to_string(), |d| d.to_string()),
            p.cost.describe(),
            p.help,
        ));
    }
    out
}

/// The FMU's and `run`'s code of a fidelity (the `fidelity` parameter: 0 beam, 1 solid).
pub fn fidelity_code(fidelity: super::Fidelity) -> i32 {
    match fidelity {
        super::Fidelity::Beam => 0,
        super::Fidelity::Solid => 1,
    }
}

/// The fidelity of a code of [`fidelity_code`].
pub fn fidelity_from_code(code: i32) -> crate::Result<super::Fidelity> {
    match code {
        0 => Ok(super::Fidelity::Beam),
        1 => Ok(super::Fidelity::Solid),
        _ => Err(crate::Error::InvalidInput(format!(
            "{code} must be 0 (beam) or 1 (solid)"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_columns_and_fmu_variables_are_unique_and_defaults_in_range() {
        for (i, p) in PARAMETERS.iter().enumerate() {
            for q in &PARAMETERS[i + 1..] {
                assert_ne!(p.name, q.name);
                assert_ne!(p.column, q.column);
                assert!(p.fmu.is_none() || p.fmu != q.fmu, "{}", p.name);
            }
            assert_eq!(p.column, p.name.replace('-', "_"), "{}", p.name);
            if let Some(d) = p.default {
                assert!(p.range.contains(d), "{} default {d}", p.name);
            }
        }
        assert!(!SATURATION.contains(0.0) && SATURATION.contains(1.0));
        assert!(!Range::Sign.contains(0.0) && !Range::Positive.contains(f64::NAN));
    }
}
