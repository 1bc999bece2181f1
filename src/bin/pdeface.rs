//! `pdeface`: the native command-line tool of pde-face.

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use pde_face::expr::{quoted, Control, Expression, Name, Overlay, OverlayOptions, Rig, Source};
use pde_face::face::{self, FaceMesher, FaceModel, ModelMeta};
use pde_face::import;
use pde_face::pde::{
    mtl_parts, sample_parameter, write_glb, write_glb_parts, write_obj, write_obj_parts, GlbTexture, Knots,
    MeshDocument, MeshOptions, Order, SolverOptions, Tangents, DEFAULT_A, DEFAULT_MODES, DEFAULT_NU, DEFAULT_NV,
    DEFAULT_ORDER, DEFAULT_TANGENTS, PLAIN_SKIN,
};

#[derive(Parser)]
#[command(name = "pdeface", version, about = "Faces built from Bloor–Wilson PDE surfaces")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the 28 × 23 generating curves as JSON: {"curves": [[[x,y,z], …23], …28], "z_mirror": z};
    /// at --order 6 also the chain's tangents on curves 1, 4, …, 28 (X_u; at --knots chord X_u over the
    /// patch's length): {"tangents": [[[x,y,z], …23], …10]}.
    Curves {
        #[command(flatten)]
        model: ModelArg,
        #[command(flatten)]
        method: MethodArgs,
        #[command(flatten)]
        output: OutputArg,
    },
    /// Make a face model and its baked texture from a textured scan and its landmarks.
    Import(ImportArgs),
    /// List the built-in models: name, attribution, licence.
    Models,
    /// List the expression controls (name, FACS number, side, what it does, other names) and every
    /// other name an expression may use, with what it means.
    Expressions {
        /// Write the lists as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Solve the nine PDE patches and write the mesh as JSON (unwelded, patch by patch), OBJ or glTF (welded).
    /// OBJ and glTF hold the eyes and the mouth's interior too, each a mesh with its material, and the
    /// surface with its openings (the eyes' and the lips') left out where they are open.
    Mesh {
        #[command(flatten)]
        model: ModelArg,
        #[command(flatten)]
        grid: MeshArgs,
        #[arg(long, value_enum, default_value_t = MeshFormat::Json)]
        format: MeshFormat,
        /// OBJ and glTF: the PDE surface alone, closed, with no eyes or mouth's interior.
        #[arg(long)]
        surface_only: bool,
        /// OBJ: also write the material library the file names (face.mtl) here.
        #[arg(long, value_name = "FILE")]
        mtl: Option<PathBuf>,
        #[command(flatten)]
        output: OutputArg,
    },
    /// Draw the face to a PNG with the renderer, offscreen (Vulkan or GL; no window needed).
    Render(RenderArgs),
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Width and height of the picture, in pixels.
    #[arg(long, default_value_t = 512)]
    size: u32,
    /// Turn the camera this many degrees about the vertical, towards the face's left (+) or right (-).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    yaw: f32,
    /// Raise the camera this many degrees above level (negative: below).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pitch: f32,
    /// Move the camera closer (> 1) or further (< 1) than the framing distance.
    #[arg(long, default_value_t = 1.0)]
    zoom: f32,
    /// The background: "transparent" or an sRGB colour as #rrggbb.
    #[arg(long, default_value = "transparent")]
    background: String,
    /// The texture image (PNG or JPEG) baked in the (U, V) domain. Default: the model's own.
    #[arg(long, value_name = "FILE")]
    texture: Option<PathBuf>,
    /// Plain skin, no texture.
    #[arg(long, conflicts_with = "texture")]
    plain: bool,
    #[command(flatten)]
    grid: MeshArgs,
    /// Lines over the face, the method laid bare, any of: "curves" (the 28 generating curves as the
    /// surface carries them; those the expression moves in orange), "patches" (the nine patches'
    /// outlines), "wireframe" (every mesh edge), separated by commas.
    #[arg(long, value_name = "LIST", default_value = "")]
    overlay: String,
    /// Where the surface's points come from: "gpu", evaluated on the GPU from the fit
    /// (as the widget draws), or "cpu", the CPU mesh. The two draw the same picture.
    #[arg(long, value_enum, default_value = "gpu")]
    path: PathArg,
    /// The PNG to write.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
}

#[derive(Args)]
struct ImportArgs {
    /// The scan: a triangle mesh with texture coordinates (Wavefront OBJ, or glTF: .gltf, .glb).
    #[arg(long, value_name = "FILE")]
    mesh: PathBuf,
    /// Its landmarks: menpo .ljson (68 iBUG points) or JSON of named points.
    #[arg(long, value_name = "FILE")]
    landmarks: PathBuf,
    /// The scan's texture image. Default: the one its material names (OBJ) or holds (glTF).
    #[arg(long, value_name = "FILE")]
    texture: Option<PathBuf>,
    /// The scan's units.
    #[arg(long, value_enum, default_value_t = UnitsArg::Cm)]
    units: UnitsArg,
    /// The angle (degrees) from straight ahead of the face's edges.
    #[arg(long, default_value_t = import::DEFAULT_EDGE_DEGREES)]
    edge: f64,
    /// Let a curve end where the scan does, short of the edge angle (for
    /// scans that are masks of the face, with no neck or sides).
    #[arg(long)]
    follow_mesh_edge: bool,
    /// Rounds of Taubin smoothing of the scan before the curves are cut
    /// from it (takes out a coarse scan's facets; 0: the scan as given).
    #[arg(long, default_value_t = import::DEFAULT_SCAN_SMOOTHING)]
    scan_smoothing: usize,
    /// How far the face's sides, beyond the eyes' outer corners, are
    /// smoothed along each curve (cm; 0: as cut).
    #[arg(long, default_value_t = import::DEFAULT_SIDE_SMOOTHING)]
    side_smoothing: f64,
    /// Where the brow curves (23–26) put their points 5 and 10 (14 and 19):
    /// "eyes", at the eyes' corners, so every point climbs straight from the
    /// eyes to the forehead, or "ends", at the brows' ends.
    #[arg(long, value_enum, default_value_t = BrowLayoutArg::Eyes)]
    brow_layout: BrowLayoutArg,
    /// Paint the texture from the landmark layout (skin, lips, brows, eyes)
    /// instead of baking the scan's: for scans that come with no photograph.
    #[arg(long, conflicts_with = "texture")]
    paint: bool,
    /// Side of the baked texture, in texels.
    #[arg(long, default_value_t = import::DEFAULT_TEXTURE_SIZE)]
    texture_size: u32,
    /// The model's name.
    #[arg(long, default_value = "")]
    name: String,
    /// Who made the scan.
    #[arg(long, default_value = "")]
    attribution: String,
    /// The scan's licence.
    #[arg(long, default_value = "")]
    license: String,
    /// The model file to write (JSON). The baked texture goes beside it, with
    /// the same name and the extension `.jpg`, unless --texture-output says otherwise.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Where to write the baked texture (.jpg or .png).
    #[arg(long, value_name = "FILE")]
    texture_output: Option<PathBuf>,
    /// Also write the landmarks, moved into the model's frame, as named JSON.
    #[arg(long, value_name = "FILE")]
    landmarks_output: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum UnitsArg {
    Mm,
    Cm,
    M,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PathArg {
    Gpu,
    Cpu,
}

#[derive(Clone, Copy, ValueEnum)]
enum BrowLayoutArg {
    Eyes,
    Ends,
}

/// The order of the PDE and its tangents, shared by `curves`, `mesh` and `render`.
#[derive(Args)]
struct MethodArgs {
    /// The order of the PDE: 4 (eq. 1 as printed: the paper's, creased at the joins) or 6
    /// (tangent-continuous joins).
    #[arg(long, default_value_t = DEFAULT_ORDER)]
    order: Order,
    /// At order 6, how the tangent at each shared curve is estimated: "c2" (those that make the
    /// surface C2 across every join), "central" (the parabola through the curve and its
    /// neighbours) or "spline" (the C2 cubic spline through every curve).
    #[arg(long, default_value_t = DEFAULT_TANGENTS)]
    tangents: Tangents,
    /// Where each patch meets its two inner curves: "centripetal" (each patch by the square roots
    /// of the neutral face's distances between its curves, X_u scaled by the patch's length: G1
    /// joins), "chord" (by the distances themselves) or "shared" (every patch at the thirds of its
    /// u, sharing X_u with its neighbours: the paper's).
    #[arg(long, default_value = "centripetal")]
    knots: Knots,
}

impl MethodArgs {
    /// The options for faces of the model `neutral` (the chord knots are
    /// its, whatever the expression).
    fn options(&self, neutral: &FaceModel) -> SolverOptions {
        let options = SolverOptions::default().with_order(self.order).with_tangents(self.tangents);
        neutral.solver_options(&options.with_knots(self.knots.clone()))
    }
}

/// The solver's and the mesh's parameters, shared by `mesh` and `render`.
#[derive(Args)]
struct MeshArgs {
    #[command(flatten)]
    method: MethodArgs,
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
}

impl MeshArgs {
    /// The options for faces of the model `neutral`.
    fn options(&self, neutral: &FaceModel) -> (SolverOptions, MeshOptions) {
        (
            self.method.options(neutral).with_modes(self.modes).with_a(self.a),
            MeshOptions::default().with_grid(self.nu, self.nv),
        )
    }

    /// The mesh of `face`, a state of the model `neutral`, with these parameters.
    fn mesh(&self, neutral: &FaceModel, face: &FaceModel) -> Result<pde_face::pde::Mesh> {
        let (options, mesh_options) = self.options(neutral);
        FaceMesher::new(&options, &mesh_options).and_then(|mut m| m.mesh(face)).context("invalid solver or mesh option")
    }
}

#[derive(Args)]
struct ModelArg {
    /// A built-in model's name or a model file (JSON). Default: the first built-in.
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
    /// An expression to put on the face, e.g. "smile:0.8, au2-left:0.5, blink": names (see
    /// `pdeface expressions`) with intensities in [0, 1] or FACS letters A-E; a bare name is 1.
    #[arg(long, value_name = "SPEC", default_value = "")]
    expression: String,
}

#[derive(Args)]
struct OutputArg {
    /// Write to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MeshFormat {
    Json,
    Obj,
    /// Binary glTF 2.0, with the model's texture (the one its file names, or a built-in's) embedded.
    Glb,
}

impl ModelArg {
    /// The model, with the expression on it.
    fn load(&self) -> Result<FaceModel> {
        let (neutral, expression) = self.load_parts()?;
        self.apply(&neutral, &expression)
    }

    /// `neutral` (this model) with `expression` (this expression) on it.
    fn apply(&self, neutral: &FaceModel, expression: &Expression) -> Result<FaceModel> {
        let name = self.model.as_deref().unwrap_or(face::BUILTIN_MODELS[0]);
        expression.apply(neutral).with_context(|| format!("the expression {:?} on {name}", self.expression))
    }

    /// The neutral model and the expression, apart.
    fn load_parts(&self) -> Result<(FaceModel, Expression)> {
        let expression = Expression::parse(&self.expression)
            .with_context(|| format!("the expression {}", quoted(&self.expression)))?;
        let name = self.model.as_deref().unwrap_or(face::BUILTIN_MODELS[0]);
        let neutral = match face::builtin(name) {
            Some(model) => model,
            None => {
                let text = read_limited(Path::new(name), face::MAX_MODEL_BYTES).with_context(|| {
                    format!(
                        "cannot read the model file {name:?} (built-in models: {})",
                        face::BUILTIN_MODELS.join(", ")
                    )
                })?;
                FaceModel::from_json(&text).with_context(|| format!("the model file {name:?} is invalid"))?
            }
        };
        for n in expression.unsupported() {
            eprintln!("pdeface: note: {} has no counterpart on this face ({}); it moves nothing", n.as_str(), n.note());
        }
        Ok((neutral, expression))
    }
}

impl OutputArg {
    /// Runs `write` on the output file (see [`write_file`]) or on standard output.
    fn write(&self, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
        match &self.output {
            Some(path) => write_file(path, write),
            None => {
                let mut out = BufWriter::new(io::stdout().lock());
                write(&mut out)?;
                Ok(out.flush()?)
            }
        }
    }
}

/// The text of `path`, read only if it is at most `max` bytes long (its
/// length is asked first, and no more than `max + 1` bytes are read in any
/// case), so that a huge file is refused before it costs memory.
fn read_limited(path: &Path, max: usize) -> Result<String> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let length = file.metadata()?.len();
    anyhow::ensure!(length <= max as u64, "it is {length} bytes long; at most {max} bytes are read");
    let mut text = String::new();
    file.take(max as u64 + 1).read_to_string(&mut text)?;
    anyhow::ensure!(text.len() <= max, "it grew past {max} bytes while being read");
    Ok(text)
}

/// Writes `path` whole or not at all: into a temporary file beside it,
/// renamed into place once `write` has finished, so that a failure leaves
/// no partial file (and a file already there as it was).
fn write_file(path: &std::path::Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => std::path::Path::new("."),
    };
    let temp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot create the output file {}", path.display()))?;
    let mut out = BufWriter::new(temp);
    write(&mut out)?;
    let temp =
        out.into_inner().map_err(|e| e.into_error()).with_context(|| format!("cannot write {}", path.display()))?;
    temp.persist(path).with_context(|| format!("cannot write the output file {}", path.display()))?;
    Ok(())
}

fn import_scan(args: &ImportArgs) -> Result<()> {
    // The landmarks first: a bad one is found before the scan is read.
    let text = read_limited(&args.landmarks, import::MAX_LANDMARK_BYTES)
        .with_context(|| format!("cannot read the landmarks {}", args.landmarks.display()))?;
    let landmarks = import::LandmarkSet::from_json(&text, &args.landmarks.display().to_string())?;
    let scan = import::Scan::read(&args.mesh)?;
    let texture = if args.paint {
        None
    } else {
        match (args.texture.clone().or_else(|| scan.texture().map(PathBuf::from)), scan.embedded_texture()) {
            (Some(texture_in), _) => {
                let image = image::open(&texture_in).with_context(|| {
                    format!("the texture {} is not an image this tool reads (JPEG or PNG)", texture_in.display())
                })?;
                Some(image.to_rgb8())
            }
            (None, Some(embedded)) => Some(embedded.clone()),
            (None, None) => {
                anyhow::bail!("{} names no texture image: give one with --texture, or --paint", args.mesh.display())
            }
        }
    };
    let texture_out = args.texture_output.clone().unwrap_or_else(|| args.output.with_extension("jpg"));
    let units = match args.units {
        UnitsArg::Mm => import::Units::Millimetres,
        UnitsArg::Cm => import::Units::Centimetres,
        UnitsArg::M => import::Units::Metres,
    };
    let texture_name = texture_out.file_name().map(|n| n.to_string_lossy().into_owned());
    let meta = ModelMeta {
        name: args.name.clone(),
        attribution: args.attribution.clone(),
        license: args.license.clone(),
        texture: texture_name,
    };
    let options = import::ImportOptions {
        units,
        edge_degrees: args.edge,
        follow_mesh_edge: args.follow_mesh_edge,
        scan_smoothing: args.scan_smoothing,
        side_smoothing: args.side_smoothing,
        brow_layout: match args.brow_layout {
            BrowLayoutArg::Eyes => import::BrowLayout::Eyes,
            BrowLayoutArg::Ends => import::BrowLayout::Ends,
        },
        meta,
    };
    let mut face = import::import_face(&scan, &landmarks, &options)?;
    let index = import::ScanIndex::new(&face.scan);
    let (mut baked, irises) = match &texture {
        Some(texture) => {
            let baked = import::bake(&face.model, &index, texture, args.texture_size)?;
            let irises = import::iris_colours(&baked);
            (baked, irises)
        }
        None => {
            let palette = import::DEFAULT_PALETTE;
            let painted = import::paint(&face.model, &face.landmarks, &palette, args.texture_size)?;
            (painted, [palette.iris.map(|c| c / 255.0); 2])
        }
    };
    // Lid skin over the texture's eyes (the renderer draws the eyeballs).
    import::lids_over_eyes(&mut baked);
    // The irises the colour of the photograph's (or the palette's).
    let mut anatomy = *face.model.anatomy();
    for (eye, colour) in anatomy.eyes.iter_mut().zip(irises) {
        eye.iris_colour = colour;
    }
    import::round_anatomy(&mut anatomy);
    face.model = face.model.with_anatomy(anatomy).context("the imported anatomy")?;
    write_file(&args.output, |out| Ok(out.write_all(face.model.to_json().as_bytes())?))
        .with_context(|| format!("cannot write the model {}", args.output.display()))?;
    save_image(&baked, &texture_out)?;
    eprintln!("wrote {} and {}", args.output.display(), texture_out.display());
    if let Some(path) = &args.landmarks_output {
        write_file(path, |out| Ok(out.write_all(face.landmarks.to_named_json().as_bytes())?))
            .with_context(|| format!("cannot write the landmarks {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    eprintln!("{}", face.fit);
    Ok(())
}

/// The quality of baked JPEG textures: the default face's stays under 300 KB.
const JPEG_QUALITY: u8 = 88;

/// Writes an image as JPEG ([`JPEG_QUALITY`]) or PNG, by the file's extension.
fn save_image(img: &image::RgbImage, path: &std::path::Path) -> Result<()> {
    let jpeg = match path.extension().and_then(|e| e.to_str()).map(str::to_lowercase).as_deref() {
        Some("jpg" | "jpeg") => true,
        Some("png") => false,
        _ => anyhow::bail!("the texture output {} must end in .jpg or .png", path.display()),
    };
    write_file(path, |out| {
        if jpeg {
            image::codecs::jpeg::JpegEncoder::new_with_quality(out, JPEG_QUALITY).encode_image(img)?
        } else {
            img.write_with_encoder(image::codecs::png::PngEncoder::new(out))?
        }
        Ok(())
    })
}

/// `pdeface expressions`: the controls, then every other name.
fn list_expressions(json: bool) -> Result<()> {
    let also_called = |c: Control| -> Vec<&str> {
        Name::all().filter(|n| n.source() != Source::Control && n.meaning() == [(c, 1.0)]).map(|n| n.as_str()).collect()
    };
    let meaning = |n: Name| -> String {
        let parts: Vec<String> = n
            .meaning()
            .iter()
            .map(|&(c, w)| if w == 1.0 { c.name().to_string() } else { format!("{}:{w}", c.name()) })
            .collect();
        parts.join(" + ")
    };
    // Names that are not a control's other name.
    let names = Name::all().filter(|&n| n.source() != Source::Control && !matches!(n.meaning(), [(_, 1.0)]));
    let mut out = std::io::stdout().lock();
    if json {
        let controls: Vec<_> = Control::all()
            .map(|c| {
                serde_json::json!({ "name": c.name(), "facs": c.facs(), "side": c.side().name(),
                                    "title": c.title(), "aliases": also_called(c) })
            })
            .collect();
        let names: Vec<_> = names
            .map(|n| {
                let parts: Vec<_> = n.meaning().iter().map(|&(c, w)| serde_json::json!([c.name(), w])).collect();
                serde_json::json!({ "name": n.as_str(), "source": n.source().name(), "supported": n.supported(),
                                    "meaning": parts, "note": n.note() })
            })
            .collect();
        serde_json::to_writer_pretty(&mut out, &serde_json::json!({ "controls": controls, "names": names }))?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(out, "{:<24} {:<5} {:<7} {:<58} also called", "control", "facs", "side", "what it does")?;
    for c in Control::all() {
        let facs = c.facs().map(|n| format!("AU{n}")).unwrap_or_else(|| "-".into());
        writeln!(
            out,
            "{:<24} {facs:<5} {:<7} {:<58} {}",
            c.name(),
            c.side().name(),
            c.title(),
            also_called(c).join(", ")
        )?;
    }
    writeln!(out, "\n{:<22} {:<9} means", "name", "from")?;
    for n in names {
        let what = if n.supported() { meaning(n) } else { "unsupported: moves nothing".to_string() };
        let note = if n.note().is_empty() { String::new() } else { format!("  ({})", n.note()) };
        writeln!(out, "{:<22} {:<9} {what}{note}", n.as_str(), n.source().name())?;
    }
    writeln!(out, "\nIntensities run from 0 to 1; FACS letters: A = 0.2, B = 0.4, C = 0.6, D = 0.8, E = 1.")?;
    Ok(())
}

/// `#rrggbb` or `transparent` as straight-alpha sRGB.
fn parse_background(text: &str) -> Result<[f32; 4]> {
    if text.eq_ignore_ascii_case("transparent") {
        return Ok([0.0; 4]);
    }
    let hex = text.strip_prefix('#').filter(|h| h.len() == 6 && h.bytes().all(|b| b.is_ascii_hexdigit()));
    let hex = hex.with_context(|| format!("the background {text:?} is neither \"transparent\" nor #rrggbb"))?;
    let channel = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).expect("checked hex") as f32 / 255.0;
    Ok([channel(0), channel(2), channel(4), 1.0])
}

/// The texture's file: `explicit`, else the one the model file names
/// (beside it), else a built-in model's own; with where it came from.
fn texture_file(model: &ModelArg, face: &FaceModel, explicit: Option<&Path>) -> Result<Option<(Vec<u8>, String)>> {
    let name = model.model.as_deref().unwrap_or(face::BUILTIN_MODELS[0]);
    let named = face.meta().texture.as_deref().filter(|_| face::builtin(name).is_none());
    let path = match (explicit, named) {
        (Some(path), _) => path.to_path_buf(),
        (None, Some(texture)) => Path::new(name).parent().unwrap_or(Path::new("")).join(texture),
        (None, None) => {
            return Ok(face::builtin_texture(name).map(|b| (b.to_vec(), format!("{name}'s built-in texture"))))
        }
    };
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read the texture {}", path.display()))?;
    Ok(Some((bytes, path.display().to_string())))
}

fn load_texture(args: &RenderArgs, face: &FaceModel) -> Result<Option<image::RgbaImage>> {
    if args.plain {
        return Ok(None);
    }
    let Some((bytes, from)) = texture_file(&args.model, face, args.texture.as_deref())? else { return Ok(None) };
    let decoded = image::load_from_memory(&bytes).with_context(|| format!("cannot read the texture {from}"))?;
    Ok(Some(decoded.to_rgba8()))
}

fn render_png(args: &RenderArgs) -> Result<()> {
    use pde_face::pde::{GridPlan, Mesher};
    use pde_face::render::camera::{MAX_PITCH_DEG, ZOOM_RANGE};
    use pde_face::render::{offscreen::Offscreen, Bounds, Camera, Lines, MeshData, Style, SurfaceData};
    // The camera's bounds: any finite yaw (it wraps), the pitch and the zoom
    // within what the camera can do (it would clamp them), checked first.
    anyhow::ensure!(args.yaw.is_finite(), "--yaw {} is not a finite number of degrees", args.yaw);
    anyhow::ensure!(
        args.pitch.is_finite() && args.pitch.abs() <= MAX_PITCH_DEG,
        "--pitch {} is not within ±{MAX_PITCH_DEG} degrees",
        args.pitch
    );
    let zoom = (1.0 / ZOOM_RANGE.1, 1.0 / ZOOM_RANGE.0);
    anyhow::ensure!(
        args.zoom.is_finite() && (zoom.0..=zoom.1).contains(&args.zoom),
        "--zoom {} is not within {} to {:.3} (1 frames the face)",
        args.zoom,
        zoom.0,
        zoom.1
    );
    let (neutral, expression) = args.model.load_parts()?;
    let face = args.model.apply(&neutral, &expression)?;
    let background = parse_background(&args.background)?;
    let texture = load_texture(args, &face)?;
    let options = OverlayOptions::parse(&args.overlay).map_err(|e| anyhow::anyhow!("--overlay: {e}"))?;
    let mut overlay = Overlay::new(options);
    let mesh = if options.any() {
        // The rig's mesh, whose mesher carries the curves the overlay draws.
        let (solver, grid) = args.grid.options(&neutral);
        let mut rig = Rig::new(&neutral, &solver, &grid).context("invalid solver or mesh option")?;
        let mesh = rig.mesh(&expression)?;
        overlay.update(&rig, &expression, &mesh);
        mesh
    } else {
        args.grid.mesh(&neutral, &face)?
    };
    let lines: Vec<Lines> =
        overlay.sets().iter().map(|s| Lines { points: s.points, segments: s.segments, colour: s.colour }).collect();
    let mut offscreen = Offscreen::new().context("cannot render")?;
    if let Some(tex) = &texture {
        offscreen.renderer().set_texture(tex.width(), tex.height(), tex.as_raw()).context("the texture")?;
    }
    // The eyes and the mouth's interior behind the openings, in the state's pose.
    let knots = args.grid.options(&neutral).0.u_knots;
    let anatomy = pde_face::drawing::anatomy(&neutral, &expression.pose(&neutral), &knots);
    offscreen.renderer().set_anatomy(Some(&anatomy)).context("the anatomy")?;
    let data =
        MeshData { positions: mesh.positions(), normals: mesh.normals(), uvs: mesh.uvs(), indices: mesh.indices() };
    let bounds = Bounds::of(mesh.positions()).context("the mesh has no finite points")?;
    let mut camera = Camera::framing(bounds);
    camera.set_angles_deg(args.yaw, args.pitch);
    camera.zoom(1.0 / args.zoom);
    let style = Style { background, textured: texture.is_some(), ..Style::default() };
    let pixels = match args.path {
        PathArg::Cpu => offscreen.render(data, &lines, args.size, args.size, &camera, &style),
        PathArg::Gpu => {
            let (solver, grid) = args.grid.options(&neutral);
            let fit = Mesher::new(face::CURVES, face::SAMPLES, &solver, &grid)
                .and_then(|m| m.fit(&face.boundary_curves()))
                .context("invalid solver or mesh option")?;
            let mut plan = GridPlan::new(face::CURVES, face::SAMPLES, &solver, &grid)?;
            let mut table = Vec::new();
            plan.write_fit(&fit, &mut table);
            let surface =
                SurfaceData { grid: plan.tables().into(), fit: &table, uvs: mesh.uvs(), indices: mesh.indices() };
            offscreen.render_surface(surface, &lines, args.size, args.size, &camera, &style)
        }
    }
    .context("cannot render")?;
    let img = image::RgbaImage::from_raw(args.size, args.size, pixels).expect("the renderer returns size² pixels");
    let format = image::ImageFormat::from_path(&args.output).unwrap_or(image::ImageFormat::Png);
    let mut encoded = io::Cursor::new(Vec::new());
    img.write_to(&mut encoded, format).with_context(|| format!("cannot encode {}", args.output.display()))?;
    write_file(&args.output, |out| Ok(out.write_all(encoded.get_ref())?))?;
    eprintln!("wrote {} ({}×{} on {})", args.output.display(), args.size, args.size, offscreen.adapter());
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render(args) => render_png(&args)?,
        Command::Import(args) => import_scan(&args)?,
        Command::Expressions { json } => list_expressions(json)?,
        Command::Models => {
            for (k, name) in face::BUILTIN_MODELS.iter().enumerate() {
                let meta = face::builtin(name).expect("listed models exist").meta().clone();
                let default = if k == 0 { " (default)" } else { "" };
                println!("{name}{default}\t{}\t{}", meta.attribution, meta.license);
            }
        }
        Command::Curves { model, method, output } => {
            let face = model.load()?;
            let curves: Vec<Vec<[f64; 3]>> =
                face.curves().iter().map(|c| c.iter().map(|p| p.to_array()).collect()).collect();
            let mut doc = serde_json::json!({ "curves": curves, "z_mirror": face.z_mirror() });
            let options = method.options(&face);
            if options.order == Order::Sixth {
                let surface = face::surface(&face, &options).context("solving the surface")?;
                doc["tangents"] = (0..=surface.patch_count())
                    .map(|q| {
                        let (patch, u) = if q == 0 { (0, 0.0) } else { (q - 1, 1.0) };
                        // X_u = L X_t: the chain's tangent, whatever the patch's length.
                        let length = options.patch_length(patch);
                        let at = |i: usize| {
                            (surface.eval(patch, u, sample_parameter(i - 1, face::SAMPLES)).du / length).to_array()
                        };
                        (1..=face::POINTS).map(at).collect::<Vec<_>>()
                    })
                    .collect::<Vec<_>>()
                    .into();
            }
            output.write(|out| {
                serde_json::to_writer(&mut *out, &doc)?;
                Ok(writeln!(out)?)
            })?;
        }
        Command::Mesh { model, grid, format, surface_only, mtl, output } => {
            let (neutral, expression) = model.load_parts()?;
            let pose = expression.pose(&neutral);
            if pose.head != [0.0; 3] || pose.head_forward != 0.0 {
                eprintln!("pdeface: note: the head's pose (AU51-58) is drawn by `render`; the mesh is written at rest");
            }
            let face = model.apply(&neutral, &expression)?;
            let mesh = grid.mesh(&neutral, &face)?;
            let anatomy = neutral.anatomy();
            let export = (!surface_only).then(|| {
                let parts = pose.parts(anatomy);
                face::Export::new(anatomy, &parts, mesh.uvs(), mesh.indices(), &grid.options(&neutral).0.u_knots)
            });
            let MeshArgs { nu, nv, modes, a, ref method } = grid;
            let order = match method.order {
                Order::Fourth => "order 4".to_string(),
                Order::Sixth => format!("order 6 ({} tangents)", method.tangents),
            };
            // Everything that can fail is done before the output is opened.
            if let Some(path) = &mtl {
                anyhow::ensure!(format == MeshFormat::Obj, "--mtl is for --format obj");
                let texture = face.meta().texture.as_deref();
                let library = match &export {
                    Some(export) => mtl_parts(&export.obj_materials(texture)),
                    None => pde_face::pde::mtl(texture),
                }?;
                write_file(path, |out| Ok(out.write_all(library.as_bytes())?))?;
            }
            let bytes = match format {
                MeshFormat::Glb => {
                    let texture = texture_file(&model, &face, None)?;
                    let texture = match &texture {
                        Some((bytes, from)) => {
                            let mime_type = match image::guess_format(bytes) {
                                Ok(image::ImageFormat::Png) => "image/png",
                                Ok(image::ImageFormat::Jpeg) => "image/jpeg",
                                _ => anyhow::bail!("the texture {from} is neither PNG nor JPEG, as glTF needs"),
                            };
                            Some(GlbTexture { bytes, mime_type })
                        }
                        None => None,
                    };
                    let name = &face.meta().name;
                    Some(match &export {
                        Some(export) => {
                            let (colour, textured) =
                                if texture.is_some() { ([1.0; 4], true) } else { (PLAIN_SKIN, false) };
                            write_glb_parts(&export.glb((&mesh).into(), name, colour, textured), name, texture)?
                        }
                        None => write_glb((&mesh).into(), name, texture)?,
                    })
                }
                _ => None,
            };
            output.write(|out| {
                match format {
                    MeshFormat::Glb => return Ok(out.write_all(bytes.as_deref().expect("made above"))?),
                    MeshFormat::Json => serde_json::to_writer(&mut *out, &MeshDocument::new(&mesh))?,
                    MeshFormat::Obj => {
                        let header = format!(
                            "pde-face mesh of model {:?}\n{order}, N = {modes}, a = {a}, {nu} × {nv} points per patch, 9 patches, welded",
                            face.meta().name
                        );
                        match &export {
                            Some(export) => write_obj_parts(&export.obj((&mesh).into()), &header, &mut &mut *out)?,
                            None => write_obj(&mesh, &header, &mut &mut *out)?,
                        }
                    }
                }
                Ok(writeln!(out)?)
            })?;
        }
    }
    Ok(())
}

/// Mesa's Vulkan device-select layer (implicit, from Debian's
/// `mesa-vulkan-drivers`) looks for the Wayland display's GPU when an
/// instance is made, and where there is no session (no
/// `XDG_RUNTIME_DIR`: a server, CI) libwayland prints "error:
/// XDG_RUNTIME_DIR is invalid or not set" twice, though the render
/// succeeds. With no session there is no display's GPU to find, so the
/// layer is switched off then, by its own variable, unless the user set it.
fn quiet_vulkan_probe() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() && std::env::var_os("NODEVICE_SELECT").is_none() {
        // At the start of main, before any thread exists.
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

fn main() -> ExitCode {
    quiet_vulkan_probe();
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that stops early (`pdeface curves | head`) is no error.
        Err(e) if e.downcast_ref::<io::Error>().is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe) => {
            ExitCode::SUCCESS
        }
        Err(e) => {
            let causes: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("pdeface: error: {}", causes.join(": "));
            ExitCode::FAILURE
        }
    }
}
