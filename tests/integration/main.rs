//! The one integration-test binary: real files, real processes.

mod allocation;
mod crosscheck;
mod docs;
mod doe;
mod energy;
mod export;
mod faults;
mod helpers;
mod native;
mod parse;
mod pipeline;
mod plan;
mod provenance;
mod report;
mod rolling;
mod slurm;
mod plugins;
mod stability;
mod sweep;
