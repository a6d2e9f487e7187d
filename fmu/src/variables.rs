//! The FMU's variable table: written once, here, and read by everything else — the
//! modelDescription.xml and documentation generators ([`crate::description`]), the value
//! storage and validation of fmi2Get*/fmi2Set* ([`crate::model`]), and the mapping of
//! parameters onto [`StabilityConfig`], of inputs onto [`OperatingPoint`] and of outputs
//! from [`StabilityReport`] (the [`Binding`] of each row).
//!
//! The generic parts of a row (base type, causality, bounds, …) are those of the shared FMI
//! crate (`corrugation_fmi2::table`); [`Binding`] is this FMU's. Value references are the row
//! indices (0, 1, 2, …), unique over all base types, so the FMI `index` of a variable in
//! `<ModelVariables>` is its value reference + 1. Names are a
//! contract (docs/contracts.md §6): extend the table, do not rename rows.

use std::sync::OnceLock;

use corrugation::stability::coupling::contact_window;
use corrugation::stability::operating_point::degrees;
use corrugation::stability::parameters::{self, Parameter, Range};
use corrugation::stability::{
    ModeReport, NormalForce, OperatingPoint, StabilityConfig, StabilityReport, WheelPoint,
};
use corrugation::wheelset::Side;

/// Number of unstable-mode output slots `mode[1]` … `mode[K]`.
pub const K_MODES: usize = 10;

/// Default normal force on the high wheel (N): the wheelset equilibrium of the default
/// configuration at the paper's Fig. 4 point (`OperatingPoint::paper_fig4()`, normal forces
/// from equilibrium), rounded to 1 N. A test checks it against the library.
pub const DEFAULT_NORMAL_FORCE_HIGH_N: f64 = 94_258.0;
/// Default normal force on the low wheel (N); see [`DEFAULT_NORMAL_FORCE_HIGH_N`].
pub const DEFAULT_NORMAL_FORCE_LOW_N: f64 = 73_156.0;

pub use corrugation_fmi2::table::{BaseType, Bounds, Causality, Start, Variability};

/// A row of this FMU's table.
pub type Variable = corrugation_fmi2::Variable<Binding>;

/// Which quantity of an unstable mode a `mode[k].*` output carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeField {
    /// Frequency (Hz).
    Frequency,
    /// Effective damping ratio ξ.
    DampingRatio,
    /// Low-rail energy share.
    LowRailShare,
    /// High-rail energy share.
    HighRailShare,
}

impl ModeField {
    const ALL: [ModeField; 4] = [
        ModeField::Frequency,
        ModeField::DampingRatio,
        ModeField::LowRailShare,
        ModeField::HighRailShare,
    ];

    fn name(self) -> &'static str {
        match self {
            ModeField::Frequency => "frequency",
            ModeField::DampingRatio => "dampingRatio",
            ModeField::LowRailShare => "lowRailShare",
            ModeField::HighRailShare => "highRailShare",
        }
    }

    fn unit(self) -> Option<&'static str> {
        match self {
            ModeField::Frequency => Some("Hz"),
            _ => None,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            ModeField::Frequency => "frequency f = |Im λ|/2π",
            ModeField::DampingRatio => "effective damping ratio ξ = −2 Re λ/|Im λ| (< −1e−6)",
            ModeField::LowRailShare => "kinetic-energy share of the low rail",
            ModeField::HighRailShare => "kinetic-energy share of the high rail",
        }
    }

    /// The field's value in `mode`.
    pub fn of(self, mode: &ModeReport) -> f64 {
        match self {
            ModeField::Frequency => mode.frequency_hz,
            ModeField::DampingRatio => mode.damping_ratio,
            // mode[k] slots hold unstable modes, which always carry their shares (ShareScope).
            ModeField::LowRailShare => mode.shares.map_or(0.0, |s| s.low_rail),
            ModeField::HighRailShare => mode.shares.map_or(0.0, |s| s.high_rail),
        }
    }
}

/// What a variable is connected to in the solver.
#[derive(Debug, Clone, Copy)]
pub enum Binding {
    /// A Real field of the configuration.
    ConfigReal(fn(&mut StabilityConfig) -> &mut f64),
    /// The fidelity (Integer 0 beam, 1 solid).
    Fidelity,
    /// The configuration file path (String).
    ConfigFile,
    /// A String field of the configuration (a profile's name or file).
    ConfigString(fn(&mut StabilityConfig) -> &mut String),
    /// The wheels' cross-section (String): a built-in wheel's name or a wheel drawing file.
    Wheel,
    /// Whether the wheel contact positions are given (Integer input 0/1): 1 takes them from
    /// the `wheelPosition*` inputs, 0 places the contacts from the contact angles.
    PositionsGiven,
    /// A Real input of the operating point.
    Input(Input),
    /// A Real output from the report; `uses_speed` when it depends on the speed input.
    OutputReal {
        /// The value in a report.
        get: fn(&StabilityReport) -> f64,
        /// Whether the value depends on `speed` (only wavelengths do).
        uses_speed: bool,
    },
    /// An Integer output from the report.
    OutputInteger(fn(&StabilityReport) -> i32),
    /// Field `field` of the k-th (1-based) unstable mode by increasing frequency; 0 if
    /// there are fewer than k unstable modes.
    Mode {
        /// Slot, 1…K.
        k: usize,
        /// Quantity.
        field: ModeField,
    },
}

/// The default configuration of the FMU (the library's, the paper's).
pub fn default_config() -> StabilityConfig {
    StabilityConfig::default()
}

/// The default operating point: the paper's Fig. 4 point with the normal forces
/// [`DEFAULT_NORMAL_FORCE_HIGH_N`] and [`DEFAULT_NORMAL_FORCE_LOW_N`].
pub fn default_operating_point() -> OperatingPoint {
    let mut op = OperatingPoint::paper_fig4();
    op.high.normal_force = NormalForce::Given(DEFAULT_NORMAL_FORCE_HIGH_N);
    op.low.normal_force = NormalForce::Given(DEFAULT_NORMAL_FORCE_LOW_N);
    op
}

/// The table, built once per process (immutable afterwards).
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build_table)
}

/// The row named `name`.
pub fn variable_by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The row with value reference `vr`.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    variables().get(vr as usize)
}

/// Lets rows be written as one call each.
struct TableBuilder {
    rows: Vec<Variable>,
    config: StabilityConfig,
    op: OperatingPoint,
}

impl TableBuilder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: &str,
        base: BaseType,
        causality: Causality,
        variability: Variability,
        unit: Option<&'static str>,
        bounds: Bounds,
        binding: Binding,
        description: &str,
    ) {
        let start = match binding {
            Binding::ConfigReal(field) => Some(Start::Real(*field(&mut self.config))),
            Binding::Fidelity => Some(Start::Integer(fidelity_code(self.config.fidelity))),
            Binding::ConfigFile => Some(Start::String(String::new())),
            Binding::ConfigString(field) => Some(Start::String(field(&mut self.config).clone())),
            Binding::PositionsGiven => Some(Start::Integer(0)),
            Binding::Wheel => Some(Start::String(self.config.wheelset.wheel.name.clone())),
            Binding::Input(input) => Some(Start::Real(input.of(&self.op))),
            Binding::OutputReal { .. } | Binding::OutputInteger(_) | Binding::Mode { .. } => None,
        };
        self.rows.push(Variable {
            vr: self.rows.len() as u32,
            name: name.to_string(),
            base,
            causality,
            variability,
            unit,
            bounds,
            start,
            binding,
            description: description.to_string(),
        });
    }

    fn parameter(
        &mut self,
        name: &str,
        unit: Option<&'static str>,
        bounds: Bounds,
        field: fn(&mut StabilityConfig) -> &mut f64,
        description: &str,
    ) {
        use Causality::Parameter;
        self.push(
            name,
            BaseType::Real,
            Parameter,
            Variability::Fixed,
            unit,
            bounds,
            Binding::ConfigReal(field),
            description,
        );
    }

    fn input(
        &mut self,
        name: &str,
        unit: Option<&'static str>,
        bounds: Bounds,
        input: Input,
        description: &str,
    ) {
        self.push(
            name,
            BaseType::Real,
            Causality::Input,
            Variability::Continuous,
            unit,
            bounds,
            Binding::Input(input),
            description,
        );
    }

    fn output(
        &mut self,
        name: &str,
        unit: Option<&'static str>,
        uses_speed: bool,
        get: fn(&StabilityReport) -> f64,
        description: &str,
    ) {
        use Causality::Output;
        self.push(
            name,
            BaseType::Real,
            Output,
            Variability::Continuous,
            unit,
            Bounds::Finite,
            Binding::OutputReal { get, uses_speed },
            description,
        );
    }
}

pub use corrugation::stability::parameters::{fidelity_code, fidelity_from_code};

/// One Real input of the operating point, in the FMU's units (m/s, N, deg, ±1, m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// `speed` (m/s).
    Speed,
    /// `normalForce*` (N).
    NormalForce(Side),
    /// `contactAngle*` (deg).
    ContactAngle(Side),
    /// `tractionAngle*` (deg).
    TractionAngle(Side),
    /// `lateralCreepSign*` (±1).
    LateralCreepSign(Side),
    /// `longitudinalCreepSign*` (±1).
    LongitudinalCreepSign(Side),
    /// `saturation*`.
    Saturation(Side),
    /// `wheelPosition*` (m).
    WheelPosition(Side),
}

impl Input {
    /// The input's value at `op` (its start value at [`default_operating_point`]).
    pub fn of(self, op: &OperatingPoint) -> f64 {
        match self {
            Input::Speed => op.speed_mps,
            Input::NormalForce(side) => op.wheel(side).normal_force.given().unwrap_or(0.0),
            Input::ContactAngle(side) => degrees(op.wheel(side).contact_angle_rad),
            Input::TractionAngle(side) => degrees(op.wheel(side).traction_angle_rad),
            Input::LateralCreepSign(side) => op.wheel(side).lateral_creep.value(),
            Input::LongitudinalCreepSign(side) => op.wheel(side).longitudinal_creep.value(),
            Input::Saturation(side) => op.wheel(side).saturation,
            Input::WheelPosition(side) => op.wheel(side).wheel_position_m.unwrap_or(0.0),
        }
    }
}

/// The FMU inputs' constructor of the operating point: `value` gives each [`Input`] in the
/// FMU's units; the normal forces are always given (an FMU input has no "absent"); the
/// wheel positions are used when `positions_given`; μ is the `mu` parameter. Checked by
/// [`OperatingPoint::validate`].
pub fn operating_point_from_inputs(
    value: impl Fn(Input) -> f64,
    positions_given: bool,
    mu: f64,
) -> Result<OperatingPoint, String> {
    let wheel = |side: Side| {
        WheelPoint::from_degrees(
            side,
            value(Input::ContactAngle(side)),
            value(Input::TractionAngle(side)),
            [
                value(Input::LateralCreepSign(side)),
                value(Input::LongitudinalCreepSign(side)),
            ],
            value(Input::Saturation(side)),
            Some(value(Input::NormalForce(side))),
            positions_given.then(|| value(Input::WheelPosition(side))),
        )
    };
    OperatingPoint {
        high: wheel(Side::High)?,
        low: wheel(Side::Low)?,
        speed_mps: value(Input::Speed),
        mu,
    }
    .validated()
    .map_err(String::from)
}

/// c of the least-damped mode at contact j (0 high, 1 low); 0 when the band holds no mode or
/// the mode does not move the contact's axial direction (c not finite).
fn coupling_c(r: &StabilityReport, j: usize) -> f64 {
    r.coupling
        .map(|k| [k.high, k.low][j].c)
        .filter(|c| c.is_finite())
        .unwrap_or(0.0)
}

/// The contact shift to the nearest window edge at contact j; 0 when not defined.
fn coupling_shift(r: &StabilityReport, j: usize) -> f64 {
    r.coupling
        .and_then(|k| [k.high, k.low][j].shift_to_edge_m)
        .unwrap_or(0.0)
}

/// The instability window of c at contact j (defined whatever the modes).
fn coupling_window(r: &StabilityReport, j: usize) -> (f64, f64) {
    contact_window(&r.contacts[j], r.config.mu)
}

/// The FMU bounds of a table row, in the FMU's unit (`wheelPosition*` in m, the row in mm).
fn bounds(row: &Parameter) -> Bounds {
    let scale = match (row.unit, row.fmu_unit) {
        ("mm", Some("m")) => 1e-3,
        _ => 1.0,
    };
    match row.range {
        Range::Closed(a, b) => Bounds::Closed(a * scale, b * scale),
        Range::LeftOpen(a, b) => Bounds::LeftOpen(a * scale, b * scale),
        Range::NonNegative => Bounds::NonNegative,
        Range::Positive => Bounds::Positive,
        Range::Sign => Bounds::Sign,
    }
}

#[rustfmt::skip]
fn build_table() -> Vec<Variable> {
    use Bounds::*;
    let mut t = TableBuilder { rows: Vec::new(), config: default_config(), op: default_operating_point() };
    // Parameters. `mu` is tunable (the friction state is cheap to change); the others shape
    // the finite-element model and are fixed after initialisation.
    t.push(parameters::fmu_name(&parameters::MU), BaseType::Real, Causality::Parameter, Variability::Tunable, None, bounds(&parameters::MU),
           Binding::ConfigReal(|c| &mut c.mu), parameters::MU.fmu_help);
    t.push("fidelity", BaseType::Integer, Causality::Parameter, Variability::Fixed, None, Closed(0.0, 1.0),
           Binding::Fidelity, "Model fidelity: 0 beam rails (Timoshenko), 1 solid rails (C3D8I hexahedra)");
    t.parameter("KRV", Some("N/m"), Positive, |c| &mut c.track.krv_n_per_m, "Fastener vertical stiffness per rail seat");
    t.parameter("KRL", Some("N/m"), Positive, |c| &mut c.track.krl_n_per_m, "Fastener lateral (and longitudinal) stiffness per rail seat");
    t.parameter("CRV", Some("N.s/m"), NonNegative, |c| &mut c.track.crv_n_s_per_m, "Fastener vertical damping per rail seat");
    t.parameter("CRL", Some("N.s/m"), NonNegative, |c| &mut c.track.crl_n_s_per_m, "Fastener lateral (and longitudinal) damping per rail seat");
    t.parameter("KSV", Some("N/m"), Positive, |c| &mut c.track.ksv_n_per_m, "Sleeper support vertical stiffness per sleeper");
    t.parameter("KSL", Some("N/m"), Positive, |c| &mut c.track.ksl_n_per_m, "Sleeper support lateral (and longitudinal) stiffness per sleeper");
    t.parameter("CSV", Some("N.s/m"), NonNegative, |c| &mut c.track.csv_n_s_per_m, "Sleeper support vertical damping per sleeper");
    t.parameter("CSL", Some("N.s/m"), NonNegative, |c| &mut c.track.csl_n_s_per_m, "Sleeper support lateral damping per sleeper");
    t.parameter("sleeperSpacing", Some("m"), Positive, |c| &mut c.track.sleeper_spacing_m, "Sleeper spacing");
    t.parameter("trackLength", Some("m"), Positive, |c| &mut c.track.track_length_m, "Length of each rail; the wheelset sits at its middle");
    t.parameter("fMin", Some("Hz"), NonNegative, |c| &mut c.solver.f_min_hz, "Lower end of the reporting band");
    t.parameter("fMax", Some("Hz"), Positive, |c| &mut c.solver.f_max_hz, "Upper end of the reporting band (setting it raises the real-mode extraction limit to at least 1.5 fMax)");
    t.push("configFile", BaseType::String, Causality::Parameter, Variability::Fixed, None, Finite,
           Binding::ConfigFile, "Path of a StabilityConfig TOML file (empty: the paper defaults); read at fmi2ExitInitializationMode, parameters set through fmi2Set* override its values; a relative path is looked up in the FMU's resources directory, then in the working directory");
    t.push("wheel", BaseType::String, Causality::Parameter, Variability::Fixed, None, Finite,
           Binding::Wheel, "The wheels' cross-section: a built-in wheel (paper, identified from the paper's Fig. 4; generic; ep2792502) or a wheel drawing file (.toml, docs/wheelset.md)");
    t.push("wheelProfile", BaseType::String, Causality::Parameter, Variability::Fixed, None, Finite,
           Binding::ConfigString(|c| &mut c.wheel_profile), "Wheel profile of the contacts and of the wheelset mesh's tread: LM (built in) or a .prw/.csv file (the curving's, for one contact geometry)");
    t.push("railProfile", BaseType::String, Causality::Parameter, Variability::Fixed, None, Finite,
           Binding::ConfigString(|c| &mut c.rail_profile), "Rail profile of the contacts: CHN60 (built in) or a .prr/.csv file");
    // Inputs: the operating point of the leading wheelset.
    // Inputs: the operating point of the leading wheelset, named, bounded and described by
    // the parameter table (stability/parameters.rs); the order fixes the value references.
    let (h, l) = (Side::High, Side::Low);
    use parameters as p;
    for (row, input) in [
        (p::SPEED, Input::Speed),
        (p::NORMAL_FORCE_HIGH, Input::NormalForce(h)),
        (p::NORMAL_FORCE_LOW, Input::NormalForce(l)),
        (p::CONTACT_ANGLE_HIGH, Input::ContactAngle(h)),
        (p::CONTACT_ANGLE_LOW, Input::ContactAngle(l)),
        (p::TRACTION_ANGLE_HIGH, Input::TractionAngle(h)),
        (p::TRACTION_ANGLE_LOW, Input::TractionAngle(l)),
        (p::LATERAL_CREEP_SIGN_HIGH, Input::LateralCreepSign(h)),
        (p::LATERAL_CREEP_SIGN_LOW, Input::LateralCreepSign(l)),
        (p::SATURATION_HIGH, Input::Saturation(h)),
        (p::SATURATION_LOW, Input::Saturation(l)),
        (p::LONGITUDINAL_CREEP_SIGN_HIGH, Input::LongitudinalCreepSign(h)),
        (p::LONGITUDINAL_CREEP_SIGN_LOW, Input::LongitudinalCreepSign(l)),
    ] {
        t.input(p::fmu_name(&row), row.fmu_unit, bounds(&row), input, row.fmu_help);
    }
    t.push("contactPositionsGiven", BaseType::Integer, Causality::Input, Variability::Discrete, None, Closed(0.0, 1.0),
           Binding::PositionsGiven, "1: the wheel contacts sit at wheelPositionHigh/wheelPositionLow (the curving's contact points); 0: where one lateral displacement of the wheelset gives both contact angles");
    for (row, input) in [
        (p::WHEEL_POSITION_HIGH, Input::WheelPosition(h)),
        (p::WHEEL_POSITION_LOW, Input::WheelPosition(l)),
    ] {
        t.input(p::fmu_name(&row), row.fmu_unit, bounds(&row), input, row.fmu_help);
    }
    // Outputs.
    t.push("nUnstable", BaseType::Integer, Causality::Output, Variability::Discrete, None, Finite,
           Binding::OutputInteger(|r| r.n_unstable as i32), "Number of unstable modes (ξ < −1e−6) in [fMin, fMax]");
    t.push("nModes", BaseType::Integer, Causality::Output, Variability::Discrete, None, Finite,
           Binding::OutputInteger(|r| r.modes.len() as i32), "Number of complex modes in [fMin, fMax]");
    t.output("minDampingRatio", None, false, |r| r.min_damping_ratio, "Least effective damping ratio ξ in [fMin, fMax] (0 if the band holds no mode)");
    t.output("frequencyAtMin", Some("Hz"), false, |r| r.frequency_at_min_hz, "Frequency of the least-damped mode");
    t.output("wavelengthAtMin", Some("m"), true, |r| r.wavelength_at_min_m, "Corrugation wavelength speed/frequency of the least-damped mode");
    t.output("lowRailShareAtMin", None, false, |r| r.low_rail_share_at_min, "Low-rail kinetic-energy share of the least-damped mode");
    t.output("highRailShareAtMin", None, false, |r| r.high_rail_share_at_min, "High-rail kinetic-energy share of the least-damped mode");
    t.output("couplingHigh", None, false, |r| coupling_c(r, 0), "Coupling diagnostic of the least-damped mode at the high wheel: c = its motion into the rail over its axial motion toward the track centre at the contact (real part of the ratio; 0 if the band holds no mode)");
    t.output("couplingLow", None, false, |r| coupling_c(r, 1), "Coupling diagnostic of the least-damped mode at the low wheel: c (see couplingHigh)");
    t.output("couplingWindowHighMin", None, false, |r| coupling_window(r, 0).0, "Lower edge of the high wheel's instability window of c: tan of the smaller of δ and δ − f s_lat atan(s μ cos α)");
    t.output("couplingWindowHighMax", None, false, |r| coupling_window(r, 0).1, "Upper edge of the high wheel's window (below the lower edge when the window wraps through ±∞: c > min or c < max)");
    t.output("couplingWindowLowMin", None, false, |r| coupling_window(r, 1).0, "Lower edge of the low wheel's instability window of c");
    t.output("couplingWindowLowMax", None, false, |r| coupling_window(r, 1).1, "Upper edge of the low wheel's instability window of c");
    t.output("couplingShiftHigh", Some("m"), false, |r| coupling_shift(r, 0), "Axial shift of the high wheel's contact toward the field side (negative: toward the flange) that brings couplingHigh to the nearest edge of its window, linearised with dc/da along the tread (the web hinge shifted the other way acts alike); 0 when not defined (no mode, a wrapped window or a flat c)");
    t.output("couplingShiftLow", Some("m"), false, |r| coupling_shift(r, 1), "Axial shift of the low wheel's contact toward the field side that brings couplingLow to the nearest edge of its window (see couplingShiftHigh)");
    for k in 1..=K_MODES {
        for field in ModeField::ALL {
            let description = format!(
                "Unstable mode {k} (by increasing frequency): {}; 0 when fewer than {k} modes are unstable",
                field.describe()
            );
            t.push(&format!("mode[{k}].{}", field.name()), BaseType::Real, Causality::Output,
                   Variability::Continuous, field.unit(), Finite, Binding::Mode { k, field }, &description);
        }
    }
    t.rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_row_indices_and_names_unique() {
        let vars = variables();
        for (i, v) in vars.iter().enumerate() {
            assert_eq!(v.vr as usize, i);
            assert_eq!(
                variable_by_name(&v.name).map(|w| w.vr),
                Some(v.vr),
                "{}",
                v.name
            );
        }
    }

    #[test]
    fn inputs_and_mu_are_the_parameter_tables() {
        let mut n = 0;
        for row in parameters::PARAMETERS {
            let Some(name) = row.fmu else { continue };
            n += 1;
            let v = variable_by_name(name).unwrap_or_else(|| panic!("no FMU variable {name}"));
            assert_eq!(v.unit, row.fmu_unit, "{name}");
            assert_eq!(v.bounds, bounds(row), "{name}");
            assert_eq!(v.description, row.fmu_help, "{name}");
        }
        assert_eq!(
            n,
            parameters::PARAMETERS.len() - 1,
            "all but the both-wheel traction angle"
        );
        // The single saturation bound: (0, 1].
        let s = variable_by_name("saturationHigh").unwrap();
        assert!(s.bounds.check(0.0).is_err() && s.bounds.check(1.0).is_ok());
    }

    #[test]
    fn starts_satisfy_bounds() {
        for v in variables() {
            match &v.start {
                Some(Start::Real(x)) => v.bounds.check(*x).unwrap(),
                Some(Start::Integer(x)) => v.bounds.check(*x as f64).unwrap(),
                Some(Start::String(_)) => {}
                None => assert_eq!(v.causality, Causality::Output, "{}", v.name),
            }
        }
    }
}
