//! The `didymos` command line (clap derive). Each subcommand's help text says what it does
//! and, for those whose machinery arrives in later releases, that it is not available yet.

use crate::catalog;
use crate::error::CommandError;
use crate::hugoniot_cmd::{self, HugoniotArgs};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// didymos: block-structured AMR Eulerian shock physics for impact cratering and momentum
/// transfer (Stickle et al. 2020 benchmark cases).
///
/// Quantities on the command line and in decks take unit strings ("5 km/s", "100 us",
/// "2.703 g/cm^3") or plain SI numbers. Exit codes: 0 success, 1 failure, 2 bad input,
/// 3 not available in this build.
#[derive(Debug, Parser)]
#[command(name = "didymos", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Log verbosity for the run log on stderr (error, warn, info, debug, trace).
    #[arg(long, global = true, default_value = "info")]
    pub log: String,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a deck file (uniform or adaptive mesh, `[amr]`) or a built-in benchmark case by name
    /// (`didymos cases` lists them; `--cppr` sets its resolution, default 20). Writes the
    /// resolved deck, history.csv, summary.json, plots, plotfiles and checkpoints to the
    /// output directory.
    Run {
        /// Built-in case name or path to a deck (.toml).
        case_or_deck: String,
        /// Override a deck value: --set path.to.key=value (repeatable; unit strings allowed).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Finest-level resolution of a built-in case in cells per projectile radius: 5, 10,
        /// 20 (default), 40 or 80.
        #[arg(long)]
        cppr: Option<u32>,
        /// Stop time, e.g. "400 us" (shorthand for --set run.end_time=...).
        #[arg(long)]
        end_time: Option<String>,
        /// Output directory (default: out/<run name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a deck and print it resolved: every value in SI, every default filled in.
    Check {
        /// Path to a deck (.toml).
        deck: PathBuf,
        /// Override a deck value: --set path.to.key=value (repeatable).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
    },
    /// List the built-in benchmark cases with a one-line description and availability.
    Cases,
    /// Continue a run from a checkpoint, bit-for-bit as if uninterrupted. A run keeps its
    /// latest checkpoint in `<output directory>/checkpoint.ckpt` (every
    /// `output.checkpoint_interval`, default end_time / 10) and the end state in
    /// `checkpoint_final.ckpt`.
    Restart {
        /// Checkpoint file (e.g. out/impact-al-rz/checkpoint.ckpt).
        checkpoint: PathBuf,
        /// New stop time, e.g. "40 us" (default: the deck's).
        #[arg(long)]
        end_time: Option<String>,
        /// Output directory (default: the checkpoint's directory).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// AMR convergence study: run a built-in case at several resolutions, then tabulate depth,
    /// diameter and each β at 100 and 400 µs with observed orders and Richardson
    /// extrapolation (convergence.csv, convergence.md) and plot all resolutions with the
    /// published values (convergence.png).
    Converge {
        /// Built-in case name.
        case: String,
        /// Resolutions in cells per projectile radius, comma separated (e.g. 5,10,20).
        #[arg(long, value_delimiter = ',', default_value = "5,10,20")]
        cppr: Vec<u32>,
        /// Override a deck value of every run: --set path.to.key=value (repeatable).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Stop time of every run, e.g. "100 us" (shorthand for --set run.end_time=...).
        #[arg(long)]
        end_time: Option<String>,
        /// Times of the tables, comma separated (default: the paper's 100 and 400 µs).
        #[arg(long, value_delimiter = ',', default_value = "100 us,400 us")]
        at: Vec<String>,
        /// Runs at once (the cores are shared between them; default 1: one run at a time on
        /// every core).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Output directory of the study (default: out/<case>-convergence).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print a run's crater and β figures at 100 and 400 µs beside the published rows of
    /// Stickle et al. (2020) Table 6 and the inter-code range widened by 5 %.
    Compare {
        /// Run directory (holds summary.json).
        run_dir: PathBuf,
    },
    /// Principal Hugoniot of a material (u_p, U_s, P, ρ, E, T) as a table, CSV, HDF5 and PNG,
    /// and the state of a symmetric (or impedance-matched) impact at a given velocity.
    Hugoniot(HugoniotArgs),
}

/// Runs the parsed command line; returns the process exit code on success (0).
pub fn dispatch(cli: Cli) -> Result<(), CommandError> {
    match cli.command {
        Command::Run {
            case_or_deck,
            mut set,
            cppr,
            end_time,
            out,
        } => {
            if let Some(t) = end_time {
                set.push(format!("run.end_time={t}"));
            }
            let deck = if catalog::find(&case_or_deck).is_some() {
                let case = crate::benchmark::runnable_case(&case_or_deck)?;
                crate::benchmark::case_deck(case, cppr, &set)?
            } else {
                deck_file(&case_or_deck, &set, cppr)?
            };
            let summary = crate::run::run_deck(&deck, out.as_deref())?;
            println!(
                "{}: t = {:.6e} s after {} cycles on {} cells in {:.1} s ({:.3e} cell updates/s/core, {} threads)\n\
                 mass closure {:.2e}, energy closure {:.2e}; outputs in {}",
                summary.name,
                summary.time,
                summary.cycles,
                summary.cells,
                summary.wall_seconds,
                summary.cell_updates_per_second_per_core,
                summary.threads,
                summary.mass_error,
                summary.energy_error,
                summary.directory
            );
            Ok(())
        }
        Command::Check { deck, set } => {
            let d = didymos_io::deck::load_deck(&deck, &set)?;
            print!("{}", d.resolved_toml());
            Ok(())
        }
        Command::Cases => {
            println!(
                "{:<14} {:<10} {:<10} description",
                "case", "runnable", "end time"
            );
            for c in catalog::CASES {
                // The stop time as the embedded deck sets it.
                let end = c
                    .deck
                    .and_then(|t| didymos_io::deck::parse_deck(c.name, t, &[]).ok())
                    .and_then(|d| d.run.end_time)
                    .map_or(String::new(), |t| format!("{:.0} us", t * 1e6));
                println!(
                    "{:<14} {:<10} {:<10} {}",
                    c.name,
                    if c.runnable { "yes" } else { "not yet" },
                    end,
                    c.summary
                );
            }
            println!(
                "\nCases from Stickle et al. (2020), Icarus 338, 113446. Run one with \
                 `didymos run <case> [--cppr 5|10|20|40|80] [--end-time T] [--out DIR]` \
                 (default 20 cppr); `didymos converge <case> --cppr 5,10,20` runs a \
                 convergence study."
            );
            Ok(())
        }
        Command::Restart {
            checkpoint,
            end_time,
            out,
        } => {
            let summary = crate::run::restart(&checkpoint, end_time, out.as_deref())?;
            println!(
                "{}: restarted from {}; t = {:.6e} s after {} cycles; mass closure {:.2e}, \
                 energy closure {:.2e}; outputs in {}",
                summary.name,
                checkpoint.display(),
                summary.time,
                summary.cycles,
                summary.mass_error,
                summary.energy_error,
                summary.directory
            );
            Ok(())
        }
        Command::Converge {
            case,
            cppr,
            mut set,
            end_time,
            at,
            jobs,
            out,
        } => {
            if let Some(t) = end_time {
                set.push(format!("run.end_time={t}"));
            }
            let times = at
                .iter()
                .map(|t| {
                    didymos_physics::units::parse_quantity(t, didymos_physics::units::Kind::Time)
                        .ok()
                        .filter(|v| *v > 0.0)
                        .ok_or_else(|| {
                            CommandError::Input(format!(
                                "--at: `{t}` is not a time > 0 (e.g. \"100 us\")"
                            ))
                        })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            let case = crate::benchmark::runnable_case(&case)?;
            let report =
                crate::benchmark::converge(case, &cppr, &set, &times, out.as_deref(), jobs)?;
            print!("{}", report.markdown);
            println!("\nwritten to {}", report.dir.display());
            Ok(())
        }
        Command::Compare { run_dir } => {
            print!("{}", crate::benchmark::compare(&run_dir)?);
            Ok(())
        }
        Command::Hugoniot(args) => hugoniot_cmd::run(&args),
    }
}

/// Reads a deck file for `didymos run` (`--cppr` belongs to the built-in cases).
fn deck_file(
    case_or_deck: &str,
    set: &[String],
    cppr: Option<u32>,
) -> Result<didymos_io::deck::Deck, CommandError> {
    let path = PathBuf::from(&case_or_deck);
    if !path.exists() && !case_or_deck.ends_with(".toml") {
        return Err(CommandError::Input(format!(
            "`{case_or_deck}` is neither a built-in case ({}) nor a deck file",
            catalog::CASES
                .iter()
                .map(|c| c.name)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let deck = didymos_io::deck::load_deck(&path, set)?;
    if cppr.is_some() {
        return Err(CommandError::Input(
            "--cppr applies to built-in benchmark cases; for a deck set mesh.cells instead".into(),
        ));
    }
    Ok(deck)
}
