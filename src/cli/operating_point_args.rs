//! The operating-point flags of `corrugation stability`, made from the parameter table
//! (src/stability/parameters.rs): one flag per row, with the row's name, help, unit, range and
//! default, so that these flags, the sweep's parameters, the FMU's inputs and
//! docs/parameters.md are written once.

use clap::{Arg, ArgMatches, Args, Command, FromArgMatches};

use crate::stability::parameters::{Parameter, Range, PARAMETERS};

/// Help heading of the table's flags in `--help`.
const HEADING: &str = "Operating point (the parameter table, docs/parameters.md)";

/// The values of the table's flags, in the table's order: a flag's default when it was not
/// given, `None` for a flag without default that was not given.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPointArgs {
    values: Vec<Option<f64>>,
}

impl OperatingPointArgs {
    /// The value of row `p` of the table (as parsed: finite or not; the range is
    /// [`crate::stability::OperatingPoint::validate`]'s to check).
    pub fn value(&self, p: &Parameter) -> Option<f64> {
        PARAMETERS
            .iter()
            .position(|row| row.name == p.name)
            .and_then(|i| self.values[i])
    }

    /// The value of a row that has a default (always present).
    pub fn value_or_default(&self, p: &Parameter) -> f64 {
        self.value(p)
            .or(p.default)
            .expect("a row with a default always has a value")
    }
}

/// The flag of one row: `--<name> <UNIT>`, its help from the row, the long help with the
/// symbol, unit, range and what a change costs.
fn flag(p: &'static Parameter) -> Arg {
    let value_name = match (p.range, p.unit) {
        (Range::Sign, _) => "±1".to_string(),
        (_, "1") => "VALUE".to_string(),
        (_, unit) => unit.to_uppercase(),
    };
    let long_help = format!(
        "{}\n\n{} in {}, range {}; a change costs the prepared analysis: {}.",
        p.help,
        p.symbol,
        p.unit,
        p.range.notation(),
        p.cost.describe()
    );
    let arg = Arg::new(p.name)
        .long(p.name)
        .value_name(value_name)
        .value_parser(clap::value_parser!(f64))
        .allow_negative_numbers(true)
        .help(p.help)
        .long_help(long_help)
        .help_heading(HEADING);
    match p.default {
        Some(default) => arg.default_value(default.to_string()),
        None => arg,
    }
}

impl Args for OperatingPointArgs {
    fn augment_args(command: Command) -> Command {
        PARAMETERS.iter().fold(command, |c, p| c.arg(flag(p)))
    }

    fn augment_args_for_update(command: Command) -> Command {
        Self::augment_args(command)
    }
}

impl FromArgMatches for OperatingPointArgs {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        Ok(Self {
            values: PARAMETERS
                .iter()
                .map(|p| matches.get_one::<f64>(p.name).copied())
                .collect(),
        })
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::parameters::{CONTACT_ANGLE_HIGH, MU, NORMAL_FORCE_LOW, SPEED};

    fn parse(args: &[&str]) -> Result<OperatingPointArgs, clap::Error> {
        let command = OperatingPointArgs::augment_args(Command::new("stability"));
        let matches = command
            .try_get_matches_from(std::iter::once("stability").chain(args.iter().copied()))?;
        OperatingPointArgs::from_arg_matches(&matches)
    }

    #[test]
    fn every_row_is_a_flag_with_its_default() {
        let given = parse(&[]).unwrap();
        for p in PARAMETERS {
            assert_eq!(given.value(p), p.default, "--{}", p.name);
        }
        assert_eq!(given.value_or_default(&SPEED), 70.0);
    }

    #[test]
    fn given_values_negative_and_non_finite_reach_the_point_as_typed() {
        let given = parse(&[
            "--contact-angle-high-deg",
            "-3.5",
            "--normal-force-low-n",
            "7e4",
            "--mu",
            "NaN",
        ])
        .unwrap();
        assert_eq!(given.value(&CONTACT_ANGLE_HIGH), Some(-3.5));
        assert_eq!(given.value(&NORMAL_FORCE_LOW), Some(7e4));
        assert!(given.value(&MU).unwrap().is_nan());
        let e = parse(&["--speed-kmh", "fast"]).unwrap_err();
        assert!(e.to_string().contains("--speed-kmh"), "{e}");
    }

    #[test]
    fn the_long_help_gives_the_rows_range_unit_and_cost() {
        let mut command = OperatingPointArgs::augment_args(Command::new("stability"));
        let help = command.render_long_help().to_string();
        assert!(help.contains("--contact-angle-high-deg <DEG>"), "{help}");
        assert!(help.contains("δ_h in deg, range [0, 75]"), "{help}");
        assert!(help.contains("[default: 37.02]"), "{help}");
        assert!(help.contains("--lateral-creep-sign-high <±1>"), "{help}");
    }
}
