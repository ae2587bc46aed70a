//! Argument parsing shared by several commands.

use candela_engine::backend::BackendChoice;
use candela_engine::components::Integrator;
use candela_systems::names::{named, names};
use clap::ValueEnum;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CompareIntegrator {
    Direct,
    Path,
}

impl From<CompareIntegrator> for Integrator {
    fn from(i: CompareIntegrator) -> Integrator {
        match i {
            CompareIntegrator::Direct => Integrator::Direct,
            CompareIntegrator::Path => Integrator::Path,
        }
    }
}

/// `--backend cpu|wgpu|auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    Cpu,
    Wgpu,
    /// A hardware GPU if one is found, else the CPU.
    Auto,
}

impl From<BackendArg> for BackendChoice {
    fn from(b: BackendArg) -> BackendChoice {
        match b {
            BackendArg::Cpu => BackendChoice::Cpu,
            BackendArg::Wgpu => BackendChoice::Wgpu,
            BackendArg::Auto => BackendChoice::Auto,
        }
    }
}

/// A parser for one of the `names` tables: its names are the possible values in --help and in
/// the error for anything else.
pub fn from_table<T: Copy + Send + Sync + 'static>(
    table: &'static [(&'static str, T)],
) -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(names(table))
        .map(move |s: String| named(table, &s).expect("a listed name"))
}
