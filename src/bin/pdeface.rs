//! `pdeface`: the native command-line tool of pde-face.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use pde_face::face::{self, FaceMesher, FaceModel};
use pde_face::pde::{
    write_obj, MeshDocument, MeshOptions, SolverOptions, DEFAULT_A, DEFAULT_MODES, DEFAULT_NU,
    DEFAULT_NV,
};

#[derive(Parser)]
#[command(
    name = "pdeface",
    version,
    about = "Faces built from Bloor–Wilson PDE surfaces"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the 28 × 23 generating curves as JSON: {"curves": [[[x,y,z], …23], …28], "z_mirror": z}.
    Curves {
        #[command(flatten)]
        model: ModelArg,
        #[command(flatten)]
        output: OutputArg,
    },
    /// Solve the nine PDE patches and write the mesh as JSON (unwelded, patch by patch) or OBJ (welded).
    Mesh {
        #[command(flatten)]
        model: ModelArg,
        /// Mesh points per patch along u (chin to forehead).
        #[arg(long, default_value_t = DEFAULT_NU)]
        nu: usize,
        /// Mesh points per patch along v (right edge to left edge).
        #[arg(long, default_value_t = DEFAULT_NV)]
        nv: usize,
        /// Fourier modes N of eq. 2.
        #[arg(long, default_value_t = DEFAULT_MODES)]
        modes: usize,
        /// The PDE parameter a of eq. 1.
        #[arg(long, default_value_t = DEFAULT_A, allow_negative_numbers = true)]
        a: f64,
        #[arg(long, value_enum, default_value_t = MeshFormat::Json)]
        format: MeshFormat,
        #[command(flatten)]
        output: OutputArg,
    },
}

#[derive(Args)]
struct ModelArg {
    /// A built-in model's name or a model file (JSON). Default: the first built-in.
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
}

#[derive(Args)]
struct OutputArg {
    /// Write to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeshFormat {
    Json,
    Obj,
}

impl ModelArg {
    fn load(&self) -> Result<FaceModel> {
        let name = self.model.as_deref().unwrap_or(face::BUILTIN_MODELS[0]);
        if let Some(model) = face::builtin(name) {
            return Ok(model);
        }
        let text = std::fs::read_to_string(name).with_context(|| {
            format!(
                "cannot read the model file {name:?} (built-in models: {})",
                face::BUILTIN_MODELS.join(", ")
            )
        })?;
        FaceModel::from_json(&text).with_context(|| format!("the model file {name:?} is invalid"))
    }
}

impl OutputArg {
    fn open(&self) -> Result<Box<dyn Write>> {
        Ok(match &self.output {
            Some(path) => Box::new(BufWriter::new(File::create(path).with_context(|| {
                format!("cannot create the output file {}", path.display())
            })?)),
            None => Box::new(BufWriter::new(io::stdout().lock())),
        })
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Curves { model, output } => {
            let face = model.load()?;
            let curves: Vec<Vec<[f64; 3]>> = face
                .curves()
                .iter()
                .map(|c| c.iter().map(|p| p.to_array()).collect())
                .collect();
            let doc = serde_json::json!({ "curves": curves, "z_mirror": face.z_mirror() });
            let mut out = output.open()?;
            serde_json::to_writer(&mut out, &doc)?;
            writeln!(out)?;
            out.flush()?;
        }
        Command::Mesh {
            model,
            nu,
            nv,
            modes,
            a,
            format,
            output,
        } => {
            let face = model.load()?;
            let options = SolverOptions::default().with_modes(modes).with_a(a);
            let mesh_options = MeshOptions::default().with_grid(nu, nv);
            let mesh = FaceMesher::new(&options, &mesh_options)
                .and_then(|mut m| m.mesh(&face))
                .context("invalid solver or mesh option")?;
            let mut out = output.open()?;
            match format {
                MeshFormat::Json => serde_json::to_writer(&mut out, &MeshDocument::new(&mesh))?,
                MeshFormat::Obj => {
                    let header = format!(
                        "pde-face mesh of model {:?}\nN = {modes}, a = {a}, {nu} × {nv} points per patch, 9 patches, welded",
                        face.meta().name
                    );
                    write_obj(&mesh, &header, &mut out)?;
                }
            }
            writeln!(out)?;
            out.flush()?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let causes: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("pdeface: error: {}", causes.join(": "));
            ExitCode::FAILURE
        }
    }
}
