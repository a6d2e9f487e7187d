//! The sweep parameters and their value specifications: `NAME=VALUES` with VALUES a
//! comma-separated list of numbers and ranges `start:stop:step` (stop included, within a
//! relative tolerance of 1e−9 of the step), e.g. `radius-m=200:800:50`,
//! `traction-angle-deg=0,15,30`, `KRV=5e7:1.2e8:1e7`, `mu=0.2:0.4:0.1,0.6`.

use crate::error::{Error, Result, ResultExt};
use crate::stability::parameters::{self, Parameter};

/// Malformed specification text ([`Error::InvalidInput`]).
fn invalid(message: String) -> Error {
    Error::InvalidInput(message)
}

/// Largest number of values one parameter may take.
pub const MAX_VALUES: usize = 100_000;

/// A sweepable parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    /// Curve radius (m).
    RadiusM,
    /// Cant (mm).
    CantMm,
    /// Friction coefficient of the curving solver (the vehicle's contact μ).
    CurveMu,
    /// Vehicle speed (km/h): the curve's with `--from-curve`, and the wavelength's.
    SpeedKmh,
    /// Contact angle, high wheel (deg).
    ContactAngleHighDeg,
    /// Contact angle, low wheel (deg).
    ContactAngleLowDeg,
    /// Traction angle of both wheels (deg).
    TractionAngleDeg,
    /// Traction angle, high wheel (deg).
    TractionAngleHighDeg,
    /// Traction angle, low wheel (deg).
    TractionAngleLowDeg,
    /// Lateral creep sign, high wheel.
    LateralCreepSignHigh,
    /// Lateral creep sign, low wheel.
    LateralCreepSignLow,
    /// Longitudinal creep sign, high wheel.
    LongitudinalCreepSignHigh,
    /// Longitudinal creep sign, low wheel.
    LongitudinalCreepSignLow,
    /// Saturation, high wheel.
    SaturationHigh,
    /// Saturation, low wheel.
    SaturationLow,
    /// Normal force, high wheel (N).
    NormalForceHighN,
    /// Normal force, low wheel (N).
    NormalForceLowN,
    /// Friction coefficient of the stability model.
    Mu,
    /// Fastener vertical stiffness (N/m).
    Krv,
    /// Fastener lateral stiffness (N/m).
    Krl,
    /// Fastener vertical damping (N·s/m).
    Crv,
    /// Fastener lateral damping (N·s/m).
    Crl,
    /// Sleeper support vertical stiffness (N/m).
    Ksv,
    /// Sleeper support lateral stiffness (N/m).
    Ksl,
    /// Sleeper support vertical damping (N·s/m).
    Csv,
    /// Sleeper support lateral damping (N·s/m).
    Csl,
    /// Sleeper spacing (m).
    SleeperSpacingM,
    /// Rail length (m).
    TrackLengthM,
    /// Reporting band, lower end (Hz).
    FMinHz,
    /// Reporting band, upper end (Hz).
    FMaxHz,
    /// Real modes extracted up to (Hz).
    FExtractHz,
}

/// What a parameter acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The curve of the curving solver (needs `--from-curve`).
    Curve,
    /// The curve (with `--from-curve`) and the speed of the operating point.
    Speed,
    /// The contact geometry or normal force of the operating point: a new model.
    Contact,
    /// The friction state of the operating point: the prepared model is reused.
    Friction,
    /// The stability configuration: a new model (except `mu`, which is a friction parameter).
    Config,
}

/// Name, CSV column, role and description of a parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    /// The parameter.
    pub param: Param,
    /// Name on the command line.
    pub name: &'static str,
    /// CSV column (with the unit).
    pub column: &'static str,
    /// What it acts on.
    pub role: Role,
    /// One-line description.
    pub help: &'static str,
}

const fn info(
    param: Param,
    name: &'static str,
    column: &'static str,
    role: Role,
    help: &'static str,
) -> ParamInfo {
    ParamInfo {
        param,
        name,
        column,
        role,
        help,
    }
}

/// A parameter of the operating-point table (stability/parameters.rs): its name, column and
/// help from the row.
const fn from_row(param: Param, row: &Parameter, role: Role) -> ParamInfo {
    info(param, row.name, row.column, role, row.help)
}

/// Every parameter, in the order in which they are applied (a both-wheel traction angle before
/// the per-wheel ones, which override it).
pub const PARAMETERS: &[ParamInfo] = &[
    info(
        Param::RadiusM,
        "radius-m",
        "radius_m",
        Role::Curve,
        "curve radius (m)",
    ),
    info(
        Param::CantMm,
        "cant-mm",
        "cant_mm",
        Role::Curve,
        "cant of the high rail (mm)",
    ),
    info(
        Param::CurveMu,
        "curve-mu",
        "curve_mu",
        Role::Curve,
        "friction coefficient of the curving solver",
    ),
    from_row(Param::SpeedKmh, &parameters::SPEED, Role::Speed),
    from_row(
        Param::ContactAngleHighDeg,
        &parameters::CONTACT_ANGLE_HIGH,
        Role::Contact,
    ),
    from_row(
        Param::ContactAngleLowDeg,
        &parameters::CONTACT_ANGLE_LOW,
        Role::Contact,
    ),
    from_row(
        Param::TractionAngleDeg,
        &parameters::TRACTION_ANGLE,
        Role::Friction,
    ),
    from_row(
        Param::TractionAngleHighDeg,
        &parameters::TRACTION_ANGLE_HIGH,
        Role::Friction,
    ),
    from_row(
        Param::TractionAngleLowDeg,
        &parameters::TRACTION_ANGLE_LOW,
        Role::Friction,
    ),
    from_row(
        Param::LateralCreepSignHigh,
        &parameters::LATERAL_CREEP_SIGN_HIGH,
        Role::Friction,
    ),
    from_row(
        Param::LateralCreepSignLow,
        &parameters::LATERAL_CREEP_SIGN_LOW,
        Role::Friction,
    ),
    from_row(
        Param::LongitudinalCreepSignHigh,
        &parameters::LONGITUDINAL_CREEP_SIGN_HIGH,
        Role::Friction,
    ),
    from_row(
        Param::LongitudinalCreepSignLow,
        &parameters::LONGITUDINAL_CREEP_SIGN_LOW,
        Role::Friction,
    ),
    from_row(
        Param::SaturationHigh,
        &parameters::SATURATION_HIGH,
        Role::Friction,
    ),
    from_row(
        Param::SaturationLow,
        &parameters::SATURATION_LOW,
        Role::Friction,
    ),
    from_row(
        Param::NormalForceHighN,
        &parameters::NORMAL_FORCE_HIGH,
        Role::Contact,
    ),
    from_row(
        Param::NormalForceLowN,
        &parameters::NORMAL_FORCE_LOW,
        Role::Contact,
    ),
    from_row(Param::Mu, &parameters::MU, Role::Friction),
    info(
        Param::Krv,
        "KRV",
        "KRV_N_per_m",
        Role::Config,
        "fastener vertical stiffness per rail seat (N/m)",
    ),
    info(
        Param::Krl,
        "KRL",
        "KRL_N_per_m",
        Role::Config,
        "fastener lateral stiffness per rail seat (N/m)",
    ),
    info(
        Param::Crv,
        "CRV",
        "CRV_N_s_per_m",
        Role::Config,
        "fastener vertical damping per rail seat (N·s/m)",
    ),
    info(
        Param::Crl,
        "CRL",
        "CRL_N_s_per_m",
        Role::Config,
        "fastener lateral damping per rail seat (N·s/m)",
    ),
    info(
        Param::Ksv,
        "KSV",
        "KSV_N_per_m",
        Role::Config,
        "sleeper support vertical stiffness (N/m)",
    ),
    info(
        Param::Ksl,
        "KSL",
        "KSL_N_per_m",
        Role::Config,
        "sleeper support lateral stiffness (N/m)",
    ),
    info(
        Param::Csv,
        "CSV",
        "CSV_N_s_per_m",
        Role::Config,
        "sleeper support vertical damping (N·s/m)",
    ),
    info(
        Param::Csl,
        "CSL",
        "CSL_N_s_per_m",
        Role::Config,
        "sleeper support lateral damping (N·s/m)",
    ),
    info(
        Param::SleeperSpacingM,
        "sleeper-spacing-m",
        "sleeper_spacing_m",
        Role::Config,
        "sleeper spacing (m)",
    ),
    info(
        Param::TrackLengthM,
        "track-length-m",
        "track_length_m",
        Role::Config,
        "rail length (m)",
    ),
    info(
        Param::FMinHz,
        "f-min-hz",
        "f_min_hz",
        Role::Config,
        "reporting band, lower end (Hz)",
    ),
    info(
        Param::FMaxHz,
        "f-max-hz",
        "f_max_hz",
        Role::Config,
        "reporting band, upper end (Hz)",
    ),
    info(
        Param::FExtractHz,
        "f-extract-hz",
        "f_extract_hz",
        Role::Config,
        "real modes extracted up to (Hz)",
    ),
];

impl Param {
    /// Its description.
    pub fn info(self) -> &'static ParamInfo {
        PARAMETERS
            .iter()
            .find(|p| p.param == self)
            .expect("every parameter is in the table")
    }

    /// Command-line name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Looks a name up (`-` and `_` are interchangeable).
    pub fn from_name(name: &str) -> Option<Param> {
        let name = name.replace('_', "-");
        PARAMETERS
            .iter()
            .find(|p| p.name.eq_ignore_ascii_case(&name))
            .map(|p| p.param)
    }

    /// Checks one value against the parameter's domain (the checks that need the whole point
    /// — band order, curve limits — are made with the point).
    pub fn check(self, value: f64) -> Result<()> {
        let name = self.name();
        let fail = |what: &str| {
            Err(Error::OutOfDomain {
                parameter: name.to_string(),
                value,
                requirement: what.to_string(),
            })
        };
        // The operating-point parameters: the table's range.
        if let Some(row) = parameters::by_name(name) {
            return if row.range.contains(value) {
                Ok(())
            } else {
                fail(&row.range.describe())
            };
        }
        match self {
            Param::CurveMu | Param::FMinHz if value < 0.0 => fail("must be ≥ 0"),
            Param::RadiusM
            | Param::Krv
            | Param::Krl
            | Param::Ksv
            | Param::Ksl
            | Param::SleeperSpacingM
            | Param::TrackLengthM
            | Param::FMaxHz
            | Param::FExtractHz
                if value <= 0.0 =>
            {
                fail("must be > 0")
            }
            Param::Crv | Param::Crl | Param::Csv | Param::Csl if value < 0.0 => {
                fail("a damping must be ≥ 0")
            }
            Param::CantMm if value.abs() > 200.0 => fail("|cant| must not exceed 200 mm"),
            // The table's parameters (above) and values in range.
            _ => Ok(()),
        }
    }
}

/// The known parameter names, comma-separated.
pub fn known_names() -> String {
    PARAMETERS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// One parameter and its values, in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// The parameter.
    pub param: Param,
    /// Its values.
    pub values: Vec<f64>,
}

/// Parses `NAME=VALUES`.
pub fn parse_spec(text: &str) -> Result<ParamSpec> {
    let (name, values) = text.split_once('=').ok_or_else(|| {
        invalid(format!(
            "'{text}' is not NAME=VALUES (e.g. radius-m=200:800:50 or mu=0.3,0.4)"
        ))
    })?;
    let name = name.trim();
    let param = Param::from_name(name).ok_or_else(|| {
        invalid(format!(
            "unknown parameter '{name}'; known: {}",
            known_names()
        ))
    })?;
    let values = parse_values(values).context(param.name())?;
    for &v in &values {
        param.check(v)?;
    }
    Ok(ParamSpec { param, values })
}

/// Parses several specifications, rejecting a parameter given twice.
pub fn parse_specs<S: AsRef<str>>(texts: &[S]) -> Result<Vec<ParamSpec>> {
    let mut specs: Vec<ParamSpec> = Vec::new();
    for text in texts {
        let spec = parse_spec(text.as_ref())?;
        if specs.iter().any(|s| s.param == spec.param) {
            return Err(invalid(format!(
                "parameter {} is given twice (give all its values in one list)",
                spec.param.name()
            )));
        }
        specs.push(spec);
    }
    Ok(specs)
}

/// Parses a comma-separated list of numbers and `start:stop:step` ranges; a value may not
/// appear twice.
pub fn parse_values(text: &str) -> Result<Vec<f64>> {
    if text.trim().is_empty() {
        return Err(invalid("no values given".into()));
    }
    let mut values = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(invalid(format!("empty item in the list '{text}'")));
        }
        if item.contains(':') {
            values.extend(parse_range(item)?);
        } else {
            values.push(number(item)?);
        }
        if values.len() > MAX_VALUES {
            return Err(invalid(format!("more than {MAX_VALUES} values")));
        }
    }
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(invalid(format!("the value {v} appears twice")));
        }
    }
    Ok(values)
}

fn number(text: &str) -> Result<f64> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| invalid(format!("'{text}' is not a number")))?;
    if !v.is_finite() {
        return Err(invalid(format!("'{text}' is not a finite number")));
    }
    Ok(v + 0.0)
}

/// `start:stop:step`, stop included within 1e−9 of a step; the values are start + i·step
/// rounded to 13 significant digits, so that 0:1:0.1 gives 0.3 and not 0.30000000000000004.
pub fn parse_range(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let [start, stop, step] = parts[..] else {
        return Err(invalid(format!(
            "the range '{text}' is not start:stop:step"
        )));
    };
    let (start, stop, step) = (number(start)?, number(stop)?, number(step)?);
    if step == 0.0 {
        return Err(invalid(format!("the range '{text}' has step 0")));
    }
    let span = (stop - start) / step;
    if span < -1e-9 {
        return Err(invalid(if start < stop {
            format!("the range '{text}' has a step of the wrong sign (from {start} up to {stop} needs a step > 0)")
        } else {
            format!("the range '{text}' is empty (from {start} down to {stop} needs a step < 0)")
        }));
    }
    let count = (span + 1e-9).floor() + 1.0;
    if !(count.is_finite() && count <= MAX_VALUES as f64) {
        return Err(invalid(format!(
            "the range '{text}' has more than {MAX_VALUES} values"
        )));
    }
    Ok((0..count as usize)
        .map(|i| round13(start + i as f64 * step))
        .collect())
}

/// Rounds to 13 significant digits (and −0 to 0).
pub fn round13(x: f64) -> f64 {
    format!("{x:.12e}").parse::<f64>().unwrap_or(x) + 0.0
}

/// The number of points of the Cartesian product.
pub fn product_len(specs: &[ParamSpec]) -> usize {
    specs.iter().map(|s| s.values.len()).product()
}

/// The values of point `index` of the Cartesian product, the first parameter varying slowest
/// (as nested loops in the order given).
pub fn product_point(specs: &[ParamSpec], index: usize) -> Vec<f64> {
    let mut rest = index;
    let mut values = vec![0.0; specs.len()];
    for (k, spec) in specs.iter().enumerate().rev() {
        let n = spec.values.len();
        values[k] = spec.values[rest % n];
        rest /= n;
    }
    values
}
