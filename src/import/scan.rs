//! A textured triangle mesh: the scan a face model is made from.

use std::path::{Path, PathBuf};

use glam::{DMat4, DVec2, DVec3};
use image::RgbImage;

use crate::import::ImportError;

/// A triangle mesh with one texture coordinate per vertex, in the scan's own
/// frame and units.
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    positions: Vec<DVec3>,
    uvs: Vec<DVec2>,
    triangles: Vec<[u32; 3]>,
    /// The texture image the mesh's material names, if any (`map_Kd`),
    /// resolved against the mesh file's folder.
    texture: Option<PathBuf>,
    /// The texture image the file holds itself (glTF), if any.
    embedded_texture: Option<RgbImage>,
}

impl Scan {
    /// A scan from its parts, checked: as many texture coordinates as
    /// positions, at least one triangle, every index in range, every value finite.
    pub fn new(
        positions: Vec<DVec3>,
        uvs: Vec<DVec2>,
        triangles: Vec<[u32; 3]>,
        texture: Option<PathBuf>,
        source: &Path,
    ) -> Result<Self, ImportError> {
        let path = source.to_path_buf();
        // No triangles first: without faces an OBJ's vt lines reach no vertex.
        if triangles.is_empty() || positions.is_empty() {
            return Err(ImportError::EmptyMesh { path });
        }
        if uvs.is_empty() {
            return Err(ImportError::NoTextureCoordinates { path });
        }
        if uvs.len() != positions.len() {
            return Err(ImportError::Mesh {
                path,
                message: format!("{} texture coordinates for {} vertices", uvs.len(), positions.len()),
            });
        }
        if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
            return Err(ImportError::Mesh { path, message: format!("vertex {} is not finite", v + 1) });
        }
        if let Some(t) = triangles.iter().position(|t| t.iter().any(|&i| i as usize >= positions.len())) {
            return Err(ImportError::Mesh {
                path,
                message: format!("triangle {} names a vertex past the {} there are", t + 1, positions.len()),
            });
        }
        Ok(Self { positions, uvs, triangles, texture, embedded_texture: None })
    }

    /// Reads a scan by its file's extension: `.obj`, or `.gltf` / `.glb`.
    pub fn read(path: &Path) -> Result<Self, ImportError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_lowercase).as_deref() {
            Some("obj") => Self::from_obj(path),
            Some("gltf" | "glb") => Self::from_gltf(path),
            _ => Err(ImportError::Mesh { path: path.to_path_buf(), message: "not .obj, .gltf or .glb".into() }),
        }
    }

    /// Reads a glTF 2.0 scene (`.gltf` or `.glb`): every triangle primitive
    /// of every node of its default scene, in world coordinates, with its
    /// first texture coordinates (flipped to OBJ's way up, t = 0 at the
    /// image's bottom) and its base colour texture.
    pub fn from_gltf(path: &Path) -> Result<Self, ImportError> {
        let bytes = std::fs::read(path)
            .map_err(|e| ImportError::Mesh { path: path.to_path_buf(), message: format!("cannot read it: {e}") })?;
        Self::from_gltf_bytes(&bytes, path.parent(), path)
    }

    /// Reads a binary glTF (`.glb`) held in memory, whose buffers and images
    /// are inside it (or `data:` URIs), as [`Scan::from_gltf`] reads a file;
    /// `path` names it in errors.
    pub fn from_glb_bytes(bytes: &[u8], path: &Path) -> Result<Self, ImportError> {
        Self::from_gltf_bytes(bytes, None, path)
    }

    /// A glTF file's bytes, its external buffers and images read from
    /// `base` (as `gltf::import` reads them).
    fn from_gltf_bytes(bytes: &[u8], base: Option<&Path>, path: &Path) -> Result<Self, ImportError> {
        let bad = |message: String| ImportError::Mesh { path: path.to_path_buf(), message };
        check_what_gltf_trusts(bytes).map_err(bad)?;
        let gltf::Gltf { document: doc, blob } = gltf::Gltf::from_slice(bytes).map_err(|e| bad(e.to_string()))?;
        let buffers = gltf::import_buffers(&doc, base, blob).map_err(|e| bad(e.to_string()))?;
        let images = gltf::import_images(&doc, base, &buffers).map_err(|e| bad(e.to_string()))?;
        let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or_else(|| bad("no scene".into()))?;
        let (mut positions, mut uvs, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
        let mut texture_index = None;
        let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
        // glTF's nodes form trees: a node met twice is a cycle (a node its
        // own descendant, which would be walked for ever) or a second parent.
        let mut seen = vec![false; doc.nodes().len()];
        while let Some((node, parent)) = stack.pop() {
            if std::mem::replace(&mut seen[node.index()], true) {
                return Err(bad(format!(
                    "node {} is reached twice from the scene (a cycle or a second parent); glTF's nodes form trees",
                    node.index()
                )));
            }
            let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
            let world = parent * local;
            stack.extend(node.children().map(|c| (c, world)));
            let Some(mesh) = node.mesh() else { continue };
            for primitive in mesh.primitives().filter(|p| p.mode() == gltf::mesh::Mode::Triangles) {
                check_accessors(&primitive).map_err(|e| bad(format!("mesh {}: {e}", mesh.index())))?;
                let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(points) = reader.read_positions() else { continue };
                let base = positions.len() as u32;
                positions.extend(points.map(|p| world.transform_point3(DVec3::from_array(p.map(f64::from)))));
                let Some(coords) = reader.read_tex_coords(0) else {
                    return Err(ImportError::NoTextureCoordinates { path: path.to_path_buf() });
                };
                uvs.extend(coords.into_f32().map(|[s, t]| DVec2::new(s as f64, 1.0 - t as f64)));
                let count = positions.len() as u32 - base;
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..count).collect(),
                };
                triangles.extend(indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
                texture_index = texture_index.or_else(|| {
                    primitive
                        .material()
                        .pbr_metallic_roughness()
                        .base_color_texture()
                        .map(|t| t.texture().source().index())
                });
            }
        }
        let mut scan = Self::new(positions, uvs, triangles, None, path)?;
        scan.embedded_texture = texture_index.and_then(|i| images.get(i)).and_then(rgb_image);
        Ok(scan)
    }

    /// Reads a Wavefront OBJ with texture coordinates (polygons are
    /// triangulated; all objects in the file are merged).
    pub fn from_obj(path: &Path) -> Result<Self, ImportError> {
        let text = std::fs::read(path)
            .map_err(|e| ImportError::Mesh { path: path.to_path_buf(), message: format!("cannot read it: {e}") })?;
        Self::from_obj_text(&text, path)
    }

    /// Reads OBJ text as [`Scan::from_obj`] reads a file: `path` names it in
    /// errors, and its folder is where a material library (and its
    /// texture) is looked for.
    pub fn from_obj_text(text: &[u8], path: &Path) -> Result<Self, ImportError> {
        check_obj_indices(text).map_err(|message| ImportError::Mesh { path: path.to_path_buf(), message })?;
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let dir = path.parent().unwrap_or(Path::new("."));
        let (models, materials) =
            tobj::load_obj_buf(&mut std::io::BufReader::new(text), &options, |mtl| tobj::load_mtl(dir.join(mtl)))
                .map_err(|e| ImportError::Mesh { path: path.to_path_buf(), message: e.to_string() })?;
        let (mut positions, mut uvs, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
        for model in &models {
            let mesh = &model.mesh;
            let base = positions.len() as u32;
            let vertices = mesh.positions.len() / 3;
            if mesh.indices.is_empty() {
                continue; // points or lines only: nothing of a surface
            }
            if mesh.texcoords.len() / 2 != vertices {
                return Err(ImportError::NoTextureCoordinates { path: path.to_path_buf() });
            }
            positions.extend(mesh.positions.chunks_exact(3).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)));
            uvs.extend(mesh.texcoords.chunks_exact(2).map(|t| DVec2::new(t[0] as f64, t[1] as f64)));
            triangles.extend(mesh.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
        }
        let texture = materials
            .ok()
            .and_then(|m| m.into_iter().find_map(|m| m.diffuse_texture))
            .map(|t| path.parent().unwrap_or(Path::new(".")).join(t));
        Self::new(positions, uvs, triangles, texture, path)
    }

    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    pub fn uvs(&self) -> &[DVec2] {
        &self.uvs
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The texture image named by the mesh's material, if any.
    pub fn texture(&self) -> Option<&Path> {
        self.texture.as_deref()
    }

    /// The texture image the mesh file holds itself, if any.
    pub fn embedded_texture(&self) -> Option<&RgbImage> {
        self.embedded_texture.as_ref()
    }

    /// The scan with every vertex mapped by `f` (texture coordinates kept).
    pub fn map_positions(&self, f: impl Fn(DVec3) -> DVec3) -> Self {
        Self { positions: self.positions.iter().map(|&p| f(p)).collect(), ..self.clone() }
    }

    /// The vertices' places: `(place, count)`, `place[v]` numbering the
    /// distinct positions `0..count` in order of first use. A scan splits a
    /// vertex where its texture coordinates jump; its copies share a place.
    pub fn places(&self) -> (Vec<usize>, usize) {
        let mut seen = std::collections::HashMap::new();
        let place = self
            .positions
            .iter()
            .map(|p| {
                let next = seen.len();
                *seen.entry(p.to_array().map(f64::to_bits)).or_insert(next)
            })
            .collect();
        (place, seen.len())
    }

    /// The scan smoothed by `iterations` rounds of Taubin's λ|μ filter
    /// (Taubin 1995, "A signal processing approach to fair surface
    /// design"): each round moves every place by `λ Δp`, then by `μ Δp`,
    /// with `Δp` the mean of its neighbours less itself, λ = [`TAUBIN_LAMBDA`],
    /// μ = [`TAUBIN_MU`]. The pair passes the low frequencies of the surface
    /// (it does not shrink it, as repeated averaging would) and takes out
    /// those near the scale of its edges: a coarse scan's facets and a fine
    /// one's noise. Places on the scan's boundary stay where they are (a
    /// mask keeps its outline); the copies of a split vertex move together
    /// ([`Scan::places`]); texture coordinates are kept.
    pub fn smoothed(&self, iterations: usize) -> Self {
        if iterations == 0 {
            return self.clone();
        }
        let (place, count) = self.places();
        let mut edges: std::collections::HashMap<(usize, usize), u32> = std::collections::HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (place[t[k] as usize], place[t[(k + 1) % 3] as usize]);
                if a != b {
                    *edges.entry((a.min(b), a.max(b))).or_default() += 1;
                }
            }
        }
        let mut neighbours = vec![Vec::new(); count];
        let mut boundary = vec![false; count];
        for (&(a, b), &uses) in &edges {
            neighbours[a].push(b);
            neighbours[b].push(a);
            if uses == 1 {
                (boundary[a], boundary[b]) = (true, true);
            }
        }
        // In order, so that the sums, and so the rebuilt faces, are the same on every run.
        neighbours.iter_mut().for_each(|n| n.sort_unstable());
        let mut at = vec![DVec3::ZERO; count];
        for (v, &k) in place.iter().enumerate() {
            at[k] = self.positions[v];
        }
        let mut next = at.clone();
        for _ in 0..iterations {
            for factor in [TAUBIN_LAMBDA, TAUBIN_MU] {
                for k in (0..count).filter(|&k| !boundary[k] && !neighbours[k].is_empty()) {
                    let mean = neighbours[k].iter().map(|&j| at[j]).sum::<DVec3>() / neighbours[k].len() as f64;
                    next[k] = at[k] + factor * (mean - at[k]);
                }
                std::mem::swap(&mut at, &mut next);
            }
        }
        Self { positions: place.iter().map(|&k| at[k]).collect(), ..self.clone() }
    }
}

/// Taubin's shrinking step λ ([`Scan::smoothed`]).
pub const TAUBIN_LAMBDA: f64 = 0.5;
/// Taubin's inflating step μ: `1/λ + 1/μ = 0.113`, a pass-band of about
/// a tenth of the mesh's highest frequency.
pub const TAUBIN_MU: f64 = -0.53;

/// Checks that every index of every face, line and point statement names
/// an element the file has: `1..=total`, or counted back from the elements
/// before its line, `-so_far..=-1`, as OBJ reads them. `tobj`'s index
/// arithmetic overflows on indices out of range (found by
/// `tests/hostile_input.rs`), so they are refused before it reads them.
fn check_obj_indices(text: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(text);
    let kind = |line: &str| match line.split_whitespace().next() {
        Some("v") => Some(0),
        Some("vt") => Some(1),
        Some("vn") => Some(2),
        _ => None,
    };
    let mut total = [0i64; 3]; // v, vt, vn
    for k in text.lines().filter_map(kind) {
        total[k] += 1;
    }
    const KIND: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    let mut so_far = [0i64; 3];
    for (number, line) in text.lines().enumerate() {
        if let Some(k) = kind(line) {
            so_far[k] += 1;
            continue;
        }
        let mut words = line.split_whitespace();
        if !matches!(words.next(), Some("f" | "l" | "p")) {
            continue;
        }
        for corner in words {
            for (k, index) in corner.split('/').enumerate().filter(|(_, i)| !i.is_empty()) {
                let (count, before) = total
                    .get(k)
                    .zip(so_far.get(k))
                    .ok_or_else(|| format!("line {}: {corner:?} has more than three indices", number + 1))?;
                let ok = index.parse::<i64>().is_ok_and(|i| (1..=*count).contains(&i) || (-before..=-1).contains(&i));
                if !ok {
                    let kind = KIND[k];
                    return Err(format!("line {}: {kind} index {index} is not one of the file's {count}", number + 1));
                }
            }
        }
    }
    Ok(())
}

/// What the gltf crate (1.4.1) takes on trust before it validates a file,
/// checked first (found by `tests/hostile_input.rs`): a binary header's
/// length, and that every primitive's `POSITION` names an accessor the file
/// has (its validation looks that accessor up unchecked and panics). A file
/// that does not parse is left to the import, which says why.
fn check_what_gltf_trusts(bytes: &[u8]) -> Result<(), String> {
    // A binary glTF's header length below the header's own 12 bytes: the
    // gltf crate subtracts 12 from it unchecked.
    if let (Some(b"glTF"), Some(length)) = (bytes.get(..4), bytes.get(8..12)) {
        let length = u32::from_le_bytes(length.try_into().expect("four bytes"));
        if length < 12 {
            return Err(format!("its header gives a length of {length} bytes, less than the header's own 12"));
        }
    }
    let Ok(gltf) = gltf::Gltf::from_slice_without_validation(bytes) else { return Ok(()) };
    let root = gltf.document.as_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
            if let Some(index) = primitive.attributes.get(&position) {
                if index.value() >= root.accessors.len() {
                    return Err(format!(
                        "mesh {m}, primitive {p}: its positions are accessor {}, but the file has {} accessors",
                        index.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// That the accessors [`Scan::from_gltf`] reads have the types glTF allows
/// them (positions three f32s, texture coordinates two f32s or normalised
/// u8s or u16s, indices one unsigned integer) and lie inside their buffer
/// views: at least one element, dense (no sparse storage), a stride no
/// shorter than an element, and the last element's end within the view.
/// The gltf crate's readers assume all this, and panic or overflow
/// otherwise (found by `tests/hostile_input.rs`).
fn check_accessors(primitive: &gltf::Primitive) -> Result<(), String> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    use gltf::Semantic;
    let attributes = primitive.attributes().map(|(semantic, a)| (Some(semantic), a));
    for (semantic, accessor) in attributes.chain(primitive.indices().map(|a| (None, a))) {
        let at = format!("primitive {}, accessor {}", primitive.index(), accessor.index());
        let kind = (accessor.data_type(), accessor.dimensions());
        let (what, allowed, fits) = match semantic {
            Some(Semantic::Positions) => ("positions", "Vec3 of F32", kind == (T::F32, D::Vec3)),
            Some(Semantic::TexCoords(0)) => {
                ("texture coordinates", "Vec2 of F32, U8 or U16", matches!(kind, (T::F32 | T::U8 | T::U16, D::Vec2)))
            }
            Some(_) => ("", "", true),
            None => ("indices", "one U8, U16 or U32", matches!(kind, (T::U8 | T::U16 | T::U32, D::Scalar))),
        };
        if !fits {
            return Err(format!("{at}: its {what} are {:?} of {:?}, not {allowed}", kind.1, kind.0));
        }
        let (size, count) = (accessor.size(), accessor.count());
        if accessor.sparse().is_some() {
            return Err(format!("{at}: sparse accessors are not read"));
        }
        let Some(view) = accessor.view() else { return Err(format!("{at}: no buffer view")) };
        let stride = view.stride().unwrap_or(size);
        let end = count
            .checked_sub(1)
            .and_then(|last| last.checked_mul(stride))
            .and_then(|x| x.checked_add(accessor.offset()))
            .and_then(|x| x.checked_add(size));
        match end {
            _ if count == 0 => return Err(format!("{at}: no elements")),
            _ if stride < size => return Err(format!("{at}: a stride of {stride} bytes for {size}-byte elements")),
            Some(end) if end <= view.length() => {}
            _ => {
                return Err(format!(
                "{at}: {count} elements of {size} bytes (stride {stride}, offset {}) do not fit its view's {} bytes",
                accessor.offset(),
                view.length()
            ))
            }
        }
    }
    Ok(())
}

/// A glTF image as RGB, for the 8-bit formats a photo texture comes in.
fn rgb_image(data: &gltf::image::Data) -> Option<RgbImage> {
    use gltf::image::Format;
    let channels = match data.format {
        Format::R8G8B8 => 3,
        Format::R8G8B8A8 => 4,
        _ => return None,
    };
    let pixels = data.pixels.chunks_exact(channels).flat_map(|p| [p[0], p[1], p[2]]).collect();
    RgbImage::from_raw(data.width, data.height, pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pde-face-scan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn reads_a_textured_quad_as_two_triangles_with_its_texture() {
        write("quad.mtl", "newmtl skin\nmap_Kd skin.jpg\n");
        let path = write(
            "quad.obj",
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl skin\nf 1/1 2/2 3/3 4/4\n",
        );
        let scan = Scan::from_obj(&path).unwrap();
        assert_eq!(scan.positions().len(), 4);
        assert_eq!(scan.triangles().len(), 2);
        assert_eq!(scan.uvs()[2], DVec2::new(1.0, 1.0));
        assert_eq!(scan.texture(), Some(path.parent().unwrap().join("skin.jpg").as_path()));
    }

    #[test]
    fn reads_a_gltf_quad_in_world_coordinates_with_flipped_texture_coordinates() {
        let mut bytes = Vec::new();
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]] {
            p.iter().for_each(|x| bytes.extend_from_slice(&x.to_le_bytes()));
        }
        for t in [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]] {
            t.iter().for_each(|x| bytes.extend_from_slice(&x.to_le_bytes()));
        }
        for i in [0u16, 1, 2, 0, 2, 3] {
            bytes.extend_from_slice(&i.to_le_bytes());
        }
        let data = base64::encode(&bytes);
        let doc = serde_json::json!({
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0, "translation": [0.0, 0.0, 5.0]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
            "buffers": [{"byteLength": bytes.len(), "uri": format!("data:application/octet-stream;base64,{data}")}],
            "bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 48},
                {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                {"buffer": 0, "byteOffset": 80, "byteLength": 12}
            ],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}
            ]
        });
        let path = write("quad.gltf", &doc.to_string());
        let scan = Scan::read(&path).unwrap();
        assert_eq!(scan.triangles().len(), 2);
        assert_eq!(scan.positions()[2], DVec3::new(1.0, 1.0, 5.0), "the node's translation applies");
        assert_eq!(scan.uvs()[0], DVec2::new(0.0, 0.0), "glTF's t = 1 (bottom) is OBJ's t = 0");
        assert!(scan.embedded_texture().is_none());
        // A node its own child (the fuzzer's find, once exports had child
        // nodes), or its parent's child, would be walked for ever; a node
        // under two parents is refused as well.
        for (roots, nodes, twice) in [
            (serde_json::json!([0]), serde_json::json!([{"mesh": 0, "children": [0]}]), 0),
            (serde_json::json!([0]), serde_json::json!([{"children": [1]}, {"mesh": 0, "children": [0]}]), 0),
            (serde_json::json!([0, 1]), serde_json::json!([{"children": [2]}, {"children": [2]}, {"mesh": 0}]), 2),
        ] {
            let mut cyclic = doc.clone();
            cyclic["scenes"] = serde_json::json!([{ "nodes": roots }]);
            cyclic["nodes"] = nodes;
            let path = write("cyclic.gltf", &cyclic.to_string());
            let err = Scan::read(&path).unwrap_err().to_string();
            assert!(err.contains(&format!("node {twice} is reached twice")), "{err}");
        }
    }

    #[test]
    fn a_mesh_without_texture_coordinates_is_refused() {
        let path = write("bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        assert!(matches!(Scan::from_obj(&path), Err(ImportError::NoTextureCoordinates { .. })));
    }

    #[test]
    fn a_missing_file_and_an_empty_mesh_say_so() {
        let err = Scan::from_obj(Path::new("/no/such/scan.obj")).unwrap_err();
        assert!(matches!(err, ImportError::Mesh { .. }) && err.to_string().contains("/no/such/scan.obj"), "{err}");
        let path = write("empty.obj", "# nothing\n");
        assert!(matches!(Scan::from_obj(&path), Err(ImportError::EmptyMesh { .. })));
        // Issue 17: points with texture coordinates but no face said "no
        // texture coordinates (vt)"; what it lacks is triangles.
        let path = write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n");
        let err = Scan::from_obj(&path).unwrap_err();
        assert!(matches!(err, ImportError::EmptyMesh { .. }) && err.to_string().contains("no triangles"), "{err}");
    }
}
