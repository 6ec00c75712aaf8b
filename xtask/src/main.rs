//! `cargo xtask <task>`: repository tasks for palpate that produce committed
//! artefacts (the mug and bottle meshes, the family of everyday objects, a
//! scenario's grasp, the documentation's figures), run the trials, and check
//! the architecture (`tidy`). One module per task; each task is a plain
//! function over a small argument struct.

mod bottle;
mod figures;
mod generated;
mod grasp;
mod mesh_topology;
mod mug;
mod object_scenarios;
mod objects;
mod tidy;
mod trials;
mod workspace;

use clap::{Parser, Subcommand};

/// Repository tasks for palpate.
#[derive(Debug, Parser)]
#[command(name = "xtask", about = "Repository tasks for palpate")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Generate the mug mesh from its documented parameters (docs/mug.md).
    Mug(mug::MugArgs),
    /// Generate the bottle mesh from its documented parameters (docs/bottle.md).
    Bottle(bottle::BottleArgs),
    /// Generate the family of everyday object meshes (docs/objects.md).
    Objects(objects::ObjectsArgs),
    /// Compute the scenario's grasp and write it into the scenario file.
    Grasp(grasp::GraspArgs),
    /// Write a scenario for every object of the family and each robot, with
    /// its grasp from `palpate grasp --write`.
    ObjectScenarios(object_scenarios::ObjectScenariosArgs),
    /// Build palpate in release and run the scenario's trials (Table I).
    Trials(trials::TrialsArgs),
    /// Draw every figure of the documentation (docs/img) from the shipped
    /// scenarios and strategies.
    Figures(figures::FiguresArgs),
    /// Check the crate dependencies and the places rapier and glam are named
    /// against ARCHITECTURE.md, and that no crate's modules import each other
    /// in a cycle.
    Tidy(tidy::TidyArgs),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().task {
        Task::Mug(args) => mug::run(&args),
        Task::Bottle(args) => bottle::run(&args),
        Task::Objects(args) => objects::run(&args),
        Task::Grasp(args) => grasp::run(&args),
        Task::ObjectScenarios(args) => object_scenarios::run(&args),
        Task::Trials(args) => trials::run(&args),
        Task::Figures(args) => figures::run(&args),
        Task::Tidy(args) => tidy::run(&args),
    }
}
