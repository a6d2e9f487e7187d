//! The `corrugation` command line.

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser, Subcommand};
use corrugation::cli::{self, CliResult};

/// Friction-induced wheelset–track vibration (short-pitch rail corrugation) on curves.
///
/// From a curve (radius, speed, cant) to the operating point of the leading wheelset
/// (`curve`), its complex eigenvalue stability (`stability`), both end to end through the FMU
/// (`run`), what-if studies (`sweep`) and the wheel–rail contact geometry (`geometry`). Every
/// command takes --help and --json; bad input exits with status 2 and a one-line reason.
#[derive(Parser, Debug)]
#[command(name = "corrugation", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Contact geometry table against lateral displacement (contact angle, rolling radius, roll).
    Geometry(cli::geometry::GeometryArgs),
    /// Quasi-static curving of a whole vehicle on a curve (R, v, cant).
    Curve(cli::curve::CurveArgs),
    /// Complex eigenvalue stability of the wheelset and track at one operating point.
    Stability(cli::stability::StabilityArgs),
    /// End to end: curve → leading wheelset's operating point → the FMU → stability verdict.
    #[command(long_about = cli::run::LONG_ABOUT)]
    Run(cli::run::RunArgs),
    /// What-if sweep over curve, operating-point, track and solver parameters, to a resumable CSV.
    #[command(long_about = cli::sweep::LONG_ABOUT)]
    Sweep(cli::sweep::SweepArgs),
    /// One verdict per curve of a line (CSV of curves), ranked by corrugation risk, resumable.
    #[command(long_about = cli::route::LONG_ABOUT)]
    Route(cli::route::RouteArgs),
    /// Build the FMI 2.0 co-simulation FMU target/fmu/WheelsetTrackStability.fmu.
    #[command(long_about = cli::fmu::LONG_ABOUT)]
    Fmu(cli::fmu::FmuArgs),
    /// Run an SSP system of FMI 2.0 co-simulation FMUs (e.g. target/fmu/CurveToStability.ssp).
    #[command(long_about = cli::cosim::LONG_ABOUT)]
    Cosim(cli::cosim::CosimArgs),
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            e.exit()
        }
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand
            ) && std::env::args().len() <= 1 =>
        {
            let commands: Vec<String> = Cli::command()
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            eprintln!(
                "a command is required: {} (see --help)",
                commands.join(", ")
            );
            std::process::exit(2);
        }
        Err(e) => {
            let text = e.to_string();
            let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
            let mut first = lines.next().unwrap_or("invalid arguments").to_string();
            // "the following required arguments were not provided:" names them below.
            if first.ends_with(':') {
                if let Some(next) = lines.next() {
                    first = format!("{first} {next}");
                }
            }
            eprintln!("{first} (see --help)");
            std::process::exit(2);
        }
    };
    let result: CliResult = match &cli.command {
        Command::Geometry(args) => cli::geometry::run(args),
        Command::Curve(args) => cli::curve::run(args),
        Command::Stability(args) => cli::stability::run(args),
        Command::Run(args) => cli::run::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::Route(args) => cli::route::run(args),
        Command::Fmu(args) => cli::fmu::run(args),
        Command::Cosim(args) => cli::cosim::run(args),
    };
    if let Err(error) = result {
        cli::end_progress_line();
        eprintln!("error: {error}");
        std::process::exit(2);
    }
}
