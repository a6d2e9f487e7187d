//! The operating-point parameter table (src/stability/parameters.rs) against what it drives:
//! the `stability` flags (name, default, help: made from it), the sweep's names, columns and checks, and
//! docs/parameters.md (regenerated with `CORRUGATION_UPDATE_DOCS=1`). The FMU's inputs are
//! checked against it in fmu/src/variables.rs.

mod common;

use clap::Args;
use common::generated_section::check_generated_section;
use corrugation::cli::stability::StabilityArgs;
use corrugation::stability::parameters::{markdown_table, Range, PARAMETERS};
use corrugation::sweep::spec::{Param, PARAMETERS as SWEEP_PARAMETERS};

#[test]
fn stability_flags_are_the_tables() {
    let command = StabilityArgs::augment_args(clap::Command::new("stability"));
    for p in PARAMETERS {
        let arg = command
            .get_arguments()
            .find(|a| a.get_long() == Some(p.name))
            .unwrap_or_else(|| panic!("no --{} flag", p.name));
        let default: Vec<f64> = arg
            .get_default_values()
            .iter()
            .map(|v| v.to_str().unwrap().parse().unwrap())
            .collect();
        assert_eq!(
            default,
            p.default.into_iter().collect::<Vec<_>>(),
            "--{}",
            p.name
        );
        assert_eq!(
            arg.get_help().map(|h| h.to_string()).as_deref(),
            Some(p.help),
            "--{}",
            p.name
        );
    }
}

#[test]
fn sweep_parameters_are_the_tables() {
    let mut found = 0;
    for p in PARAMETERS {
        let Some(param) = Param::from_name(p.name) else {
            // Only the contact positions are not swept.
            assert!(p.name.starts_with("wheel-position-"), "{}", p.name);
            continue;
        };
        found += 1;
        let info = param.info();
        assert_eq!(
            (info.name, info.column, info.help),
            (p.name, p.column, p.help)
        );
        // The sweep's check is the table's range.
        let probes = match p.range {
            Range::Closed(a, b) | Range::LeftOpen(a, b) => {
                vec![a, b, a - 1.0, b + 1.0, 0.5 * (a + b)]
            }
            Range::NonNegative | Range::Positive => vec![-1.0, 0.0, 1.0],
            Range::Sign => vec![-1.0, 0.0, 1.0, 2.0],
        };
        for v in probes {
            assert_eq!(
                param.check(v).is_ok(),
                p.range.contains(v),
                "{}={v}",
                p.name
            );
        }
    }
    assert_eq!(found, PARAMETERS.len() - 2);
    assert!(SWEEP_PARAMETERS.len() > found);
}

#[test]
fn docs_list_the_table() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/parameters.md");
    check_generated_section(&path, "parameters", &markdown_table());
}
