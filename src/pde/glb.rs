//! Writing meshes out as binary glTF 2.0 (`.glb`): one mesh, one node, an
//! optional base-colour texture, all in one file.
//!
//! The mesh is written as drawn: the welded vertices with their normals,
//! texture coordinates `(s, t) = (V, 1 − U)` (glTF's t runs down the image,
//! and a texture baked upright has U running up, as the renderer samples
//! it), and triangles counter-clockwise from the side the normals face,
//! which is glTF's front. The face is an open surface, so the material is
//! double-sided. Model units are centimetres (conventions §1) and glTF's
//! are metres: the node scales by 0.01 and the data stays as the model has
//! it.
//!
//! The JSON part is written with `serde_json` and framed by the `gltf`
//! crate's `Glb`; the tests read every file back with `gltf`'s importer,
//! which validates it. (`gltf-json`'s full typed document, tried first, made the
//! solver's wasm 24 KB gzipped larger, and `serde_json::json!` 14 KB; these
//! few derived structs cost far less.)

use serde::Serialize;

use crate::pde::MeshArrays;

/// An image to embed as the base colour, with its MIME type
/// (`image/jpeg` or `image/png`, the two glTF allows).
#[derive(Clone, Copy, Debug)]
pub struct GlbTexture<'a> {
    pub bytes: &'a [u8],
    pub mime_type: &'a str,
}

/// The base colour without a texture: the renderer's plain skin, in linear
/// light as glTF's factors are.
pub const PLAIN_SKIN: [f32; 4] = [0.73, 0.45, 0.32, 1.0];

/// Checks `mesh`'s arrays agree and name only its vertices.
fn validate(mesh: &MeshArrays<'_>) -> Result<(), GltfError> {
    let n = mesh.positions.len();
    let bad = |m: String| Err(GltfError::Mesh(m));
    if n == 0 || mesh.normals.len() != n || !(mesh.uvs.len() == n || mesh.uvs.is_empty()) {
        return bad(format!("{n} positions, {} normals, {} texture coordinates", mesh.normals.len(), mesh.uvs.len()));
    }
    if !mesh.indices.len().is_multiple_of(3) || mesh.indices.is_empty() {
        return bad(format!("{} triangle corners", mesh.indices.len()));
    }
    if let Some(at) = mesh.indices.iter().position(|&i| i as usize >= n) {
        return bad(format!("corner {at} is vertex {}, past the {n} vertices", mesh.indices[at]));
    }
    if let Some(at) = mesh.positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return bad(format!("position {at} is not finite"));
    }
    Ok(())
}

/// Why a glTF could not be written.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GltfError {
    #[error("a glTF texture is image/jpeg or image/png, not {0:?}")]
    MimeType(String),
    #[error("the mesh cannot be written: {0}")]
    Mesh(String),
    #[error("the glTF could not be written: {0}")]
    Write(String),
}

/// The mesh as a `.glb` file named `name`, with `texture` as its base
/// colour when given (see the module docs for the conventions). A mesh
/// whose arrays disagree, or name vertices it lacks, is refused.
pub fn write_glb(mesh: MeshArrays<'_>, name: &str, texture: Option<GlbTexture<'_>>) -> Result<Vec<u8>, GltfError> {
    let material = GlbMaterial {
        name: "skin",
        colour: if texture.is_some() { [1.0; 4] } else { PLAIN_SKIN },
        textured: texture.is_some(),
        roughness: 0.6,
    };
    write_glb_parts(&[GlbPart { name, mesh, material }], name, texture)
}

/// A part of a [`write_glb_parts`] file: a mesh of its own and its
/// material. Its texture coordinates may be empty where its material has
/// no texture.
#[derive(Clone, Copy, Debug)]
pub struct GlbPart<'a> {
    pub name: &'a str,
    pub mesh: MeshArrays<'a>,
    pub material: GlbMaterial<'a>,
}

/// A part's material: a base colour in linear light (times the file's
/// texture where `textured`), not metallic, double-sided.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlbMaterial<'a> {
    pub name: &'a str,
    pub colour: [f32; 4],
    pub textured: bool,
    pub roughness: f32,
}

/// The parts as one `.glb` file named `name`: a node scaling centimetres
/// to metres, with a child node and mesh for each part, each part's
/// material once by name, `texture` the base colour of those whose
/// material is textured. A part whose arrays disagree, or a textured one
/// with no texture coordinates, is refused.
pub fn write_glb_parts(
    parts: &[GlbPart<'_>],
    name: &str,
    texture: Option<GlbTexture<'_>>,
) -> Result<Vec<u8>, GltfError> {
    if parts.is_empty() {
        return Err(GltfError::Mesh("no parts".to_string()));
    }
    for part in parts {
        validate(&part.mesh).map_err(|e| match e {
            GltfError::Mesh(m) if parts.len() > 1 => GltfError::Mesh(format!("{}: {m}", part.name)),
            e => e,
        })?;
        if part.material.textured && part.mesh.uvs.is_empty() {
            return Err(GltfError::Mesh(format!("{}: a textured part needs texture coordinates", part.name)));
        }
    }
    if let Some(t) = texture.filter(|t| !matches!(t.mime_type, "image/jpeg" | "image/png")) {
        return Err(GltfError::MimeType(t.mime_type.to_string()));
    }
    let mut bin = Vec::new();
    let mut buffer_views = Vec::new();
    // Appends bytes, 4-aligned, as a buffer view (with its target, if any).
    let mut view = |bytes: &[u8], target: Option<u32>| {
        bin.resize(bin.len().next_multiple_of(4), 0);
        buffer_views.push(View { buffer: 0, byte_offset: bin.len(), byte_length: bytes.len(), target });
        bin.extend_from_slice(bytes);
        buffer_views.len() - 1
    };
    let vertex = Some(ARRAY_BUFFER);
    let accessor = |buffer_view, count, kind, component_type| Accessor {
        buffer_view,
        component_type,
        count,
        kind,
        min: None,
        max: None,
    };
    let (mut accessors, mut meshes, mut materials, mut nodes) =
        (Vec::new(), Vec::new(), Vec::<Material>::new(), Vec::new());
    nodes.push(Node {
        mesh: None,
        name: name.to_string(),
        scale: Some([0.01; 3]),
        children: (1..=parts.len()).collect(),
    });
    for (k, part) in parts.iter().enumerate() {
        let mesh = part.mesh;
        let n = mesh.positions.len();
        let lo = mesh.positions.iter().fold([f32::INFINITY; 3], |a, p| std::array::from_fn(|k| a[k].min(p[k])));
        let hi = mesh.positions.iter().fold([f32::NEG_INFINITY; 3], |a, p| std::array::from_fn(|k| a[k].max(p[k])));
        let first = accessors.len();
        accessors.push(Accessor {
            min: Some(lo),
            max: Some(hi),
            ..accessor(view(bytemuck::cast_slice(mesh.positions), vertex), n, "VEC3", FLOAT)
        });
        accessors.push(accessor(view(bytemuck::cast_slice(mesh.normals), vertex), n, "VEC3", FLOAT));
        let texcoord_0 = (!mesh.uvs.is_empty()).then(|| {
            let uvs: Vec<[f32; 2]> = mesh.uvs.iter().map(|&[u, v]| [v, 1.0 - u]).collect();
            accessors.push(accessor(view(bytemuck::cast_slice(&uvs), vertex), n, "VEC2", FLOAT));
            accessors.len() - 1
        });
        accessors.push(accessor(
            view(bytemuck::cast_slice(mesh.indices), Some(ELEMENT_ARRAY_BUFFER)),
            mesh.indices.len(),
            "SCALAR",
            UNSIGNED_INT,
        ));
        let textured = part.material.textured && texture.is_some();
        let material = match materials.iter().position(|m| m.name == part.material.name) {
            Some(m) => m,
            None => {
                materials.push(Material {
                    name: part.material.name.to_string(),
                    double_sided: true,
                    pbr_metallic_roughness: Pbr {
                        base_color_factor: part.material.colour,
                        base_color_texture: textured.then_some(TextureInfo { index: 0 }),
                        metallic_factor: 0.0,
                        roughness_factor: part.material.roughness,
                    },
                });
                materials.len() - 1
            }
        };
        meshes.push(MeshEntry {
            name: part.name.to_string(),
            primitives: [Primitive {
                attributes: Attributes { position: first, normal: first + 1, texcoord_0 },
                indices: accessors.len() - 1,
                material,
                mode: TRIANGLES,
            }],
        });
        nodes.push(Node { mesh: Some(k), name: part.name.to_string(), scale: None, children: Vec::new() });
    }
    let image = texture.map(|t| Image { buffer_view: view(t.bytes, None), mime_type: t.mime_type });
    bin.resize(bin.len().next_multiple_of(4), 0);
    let textured = image.is_some();
    let doc = Document {
        asset: Asset { version: "2.0", generator: concat!("pde-face ", env!("CARGO_PKG_VERSION")) },
        scene: 0,
        scenes: [Scene { nodes: [0] }],
        nodes,
        meshes,
        materials,
        samplers: textured
            .then_some(Sampler {
                mag_filter: LINEAR,
                min_filter: LINEAR_MIPMAP_LINEAR,
                wrap_s: CLAMP_TO_EDGE,
                wrap_t: CLAMP_TO_EDGE,
            })
            .into_iter()
            .collect(),
        textures: textured.then_some(TextureEntry { source: 0, sampler: 0 }).into_iter().collect(),
        images: image.into_iter().collect(),
        accessors,
        buffer_views,
        buffers: [Buffer { byte_length: bin.len() }],
    };
    let text = serde_json::to_vec(&doc).map_err(|e| GltfError::Write(e.to_string()))?;
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header { magic: *b"glTF", version: 2, length: 0 },
        json: text.into(),
        bin: Some(bin.into()),
    };
    glb.to_vec().map_err(|e| GltfError::Write(e.to_string()))
}

// The parts of a glTF 2.0 document this writer uses, field for field as
// the specification names them.

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Document<'a> {
    asset: Asset,
    scene: u32,
    scenes: [Scene; 1],
    nodes: Vec<Node>,
    meshes: Vec<MeshEntry>,
    materials: Vec<Material>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    samplers: Vec<Sampler>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    textures: Vec<TextureEntry>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    images: Vec<Image<'a>>,
    accessors: Vec<Accessor>,
    buffer_views: Vec<View>,
    buffers: [Buffer; 1],
}

#[derive(Serialize)]
struct Asset {
    version: &'static str,
    generator: &'static str,
}

#[derive(Serialize)]
struct Scene {
    nodes: [u32; 1],
}

#[derive(Serialize)]
struct Node {
    #[serde(skip_serializing_if = "Option::is_none")]
    mesh: Option<usize>,
    name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    scale: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    children: Vec<usize>,
}

#[derive(Serialize)]
struct MeshEntry {
    name: String,
    primitives: [Primitive; 1],
}

#[derive(Serialize)]
struct Primitive {
    attributes: Attributes,
    indices: usize,
    material: usize,
    mode: u32,
}

#[derive(Serialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
struct Attributes {
    position: usize,
    normal: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    texcoord_0: Option<usize>,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Material {
    name: String,
    double_sided: bool,
    pbr_metallic_roughness: Pbr,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Pbr {
    base_color_factor: [f32; 4],
    #[serde(skip_serializing_if = "Option::is_none")]
    base_color_texture: Option<TextureInfo>,
    metallic_factor: f32,
    roughness_factor: f32,
}

#[derive(Serialize)]
struct TextureInfo {
    index: u32,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Sampler {
    mag_filter: u32,
    min_filter: u32,
    wrap_s: u32,
    wrap_t: u32,
}

#[derive(Serialize)]
struct TextureEntry {
    source: u32,
    sampler: u32,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Image<'a> {
    buffer_view: usize,
    mime_type: &'a str,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Accessor {
    buffer_view: usize,
    component_type: u32,
    count: usize,
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    min: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max: Option<[f32; 3]>,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct View {
    buffer: u32,
    byte_offset: usize,
    byte_length: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    target: Option<u32>,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Buffer {
    byte_length: usize,
}

// glTF 2.0's enumerations (WebGL's constants).
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const TRIANGLES: u32 = 4;
const LINEAR: u32 = 9729;
const LINEAR_MIPMAP_LINEAR: u32 = 9987;
const CLAMP_TO_EDGE: u32 = 33071;

#[cfg(all(test, feature = "import"))]
mod tests {
    use super::*;
    use crate::pde::test_curves::{smooth_chain, CurveShape};
    use crate::pde::Mesh;
    use crate::pde::{MeshOptions, Mesher, SolverOptions};

    fn small_mesh() -> Mesh {
        let curves = smooth_chain(7, 46, CurveShape::Wavy);
        let options = SolverOptions::default().placed(&curves);
        let mut m = Mesher::new(7, 46, &options, &MeshOptions::default().with_grid(4, 5)).unwrap();
        m.mesh(&curves).unwrap()
    }

    /// A 2 × 1 PNG: red, then blue.
    fn png() -> Vec<u8> {
        let img = image::RgbaImage::from_raw(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 255]).unwrap();
        let mut out = std::io::Cursor::new(Vec::new());
        img.write_to(&mut out, image::ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn a_glb_reads_back_as_the_mesh_with_its_texture() {
        let mesh = small_mesh();
        let png = png();
        let glb =
            write_glb((&mesh).into(), "test face", Some(GlbTexture { bytes: &png, mime_type: "image/png" })).unwrap();
        let (doc, buffers, images) = gltf::import_slice(&glb).expect("a valid glTF");
        let root = doc.default_scene().unwrap().nodes().next().unwrap();
        assert_eq!(root.transform().decomposed().2, [0.01; 3], "centimetres to metres");
        let node = root.children().next().expect("the part's node");
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        let reader = prim.reader(|b| Some(&buffers[b.index()]));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(positions, mesh.positions());
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        assert_eq!(normals, mesh.normals());
        let texcoords: Vec<[f32; 2]> = reader.read_tex_coords(0).unwrap().into_f32().collect();
        for (st, uv) in texcoords.iter().zip(mesh.uvs()) {
            assert_eq!(*st, [uv[1], 1.0 - uv[0]], "s = V, t = 1 − U");
        }
        let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(indices, mesh.indices());
        let bounds = prim.bounding_box();
        let lo = positions.iter().fold([f32::INFINITY; 3], |a, p| std::array::from_fn(|k| a[k].min(p[k])));
        assert_eq!(bounds.min, lo);
        let material = prim.material();
        assert!(material.double_sided());
        let info = material.pbr_metallic_roughness().base_color_texture().expect("the texture");
        assert_eq!(info.texture().source().index(), 0);
        assert_eq!((images[0].width, images[0].height), (2, 1));
        assert_eq!(&images[0].pixels[..3], &[255, 0, 0], "the image as given");
    }

    #[test]
    fn a_glb_without_a_texture_is_plain_skin_and_a_bad_type_is_refused() {
        let mesh = small_mesh();
        let glb = write_glb((&mesh).into(), "plain", None).unwrap();
        let (doc, _, images) = gltf::import_slice(&glb).unwrap();
        let material = doc.materials().next().unwrap();
        assert!(material.pbr_metallic_roughness().base_color_texture().is_none() && images.is_empty());
        assert_eq!(material.pbr_metallic_roughness().base_color_factor(), PLAIN_SKIN);
        let err =
            write_glb((&mesh).into(), "x", Some(GlbTexture { bytes: b"GIF89a", mime_type: "image/gif" })).unwrap_err();
        assert_eq!(err.to_string(), "a glTF texture is image/jpeg or image/png, not \"image/gif\"");
        let arrays = MeshArrays::from(&mesh);
        let past = [0, 1, mesh.positions().len() as u32];
        let err = write_glb(MeshArrays { indices: &past, ..arrays }, "x", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("the mesh cannot be written: corner 2 is vertex {0}, past the {0} vertices", past[2])
        );
        let err = write_glb(MeshArrays { uvs: &arrays.uvs[1..], ..arrays }, "x", None).unwrap_err();
        assert!(err.to_string().contains("texture coordinates"), "{err}");
    }
}
