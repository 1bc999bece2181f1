//! Writing meshes out: Wavefront OBJ (welded) and the JSON mesh document
//! (unwelded, so that a point is found by its patch and grid index).

use std::io::{self, Write};

use serde::Serialize;

use crate::pde::mesh::push_grid_triangles;
use crate::pde::Mesh;

/// A triangle mesh as parallel arrays, as [`Mesh`] holds it (see its
/// docs for the texture coordinates' meaning).
#[derive(Clone, Copy, Debug)]
pub struct MeshArrays<'a> {
    pub positions: &'a [[f32; 3]],
    pub normals: &'a [[f32; 3]],
    pub uvs: &'a [[f32; 2]],
    pub indices: &'a [u32],
}

impl<'a> From<&'a Mesh> for MeshArrays<'a> {
    fn from(mesh: &'a Mesh) -> Self {
        MeshArrays { positions: mesh.positions(), normals: mesh.normals(), uvs: mesh.uvs(), indices: mesh.indices() }
    }
}

/// The JSON mesh document: `positions`, `normals` and `uvs` of the unwelded
/// `P · nu · nv` points, patch by patch, each patch u-major then v, and
/// `indices` of its triangles into those lists.
#[derive(Debug, Serialize)]
pub struct MeshDocument<'a> {
    pub patches: usize,
    pub nu: usize,
    pub nv: usize,
    pub positions: Vec<&'a [f32; 3]>,
    pub normals: Vec<&'a [f32; 3]>,
    pub uvs: Vec<&'a [f32; 2]>,
    pub indices: Vec<u32>,
}

impl<'a> MeshDocument<'a> {
    pub fn new(mesh: &'a Mesh) -> Self {
        let (nu, nv) = (mesh.nu(), mesh.nv());
        let mut indices = Vec::with_capacity(mesh.patches() * (nu - 1) * (nv - 1) * 6);
        for p in 0..mesh.patches() {
            push_grid_triangles(&mut indices, (p * nu * nv) as u32, nu, nv);
        }
        Self {
            patches: mesh.patches(),
            nu,
            nv,
            positions: mesh.unwelded().map(|k| &mesh.positions()[k]).collect(),
            normals: mesh.unwelded().map(|k| &mesh.normals()[k]).collect(),
            uvs: mesh.unwelded().map(|k| &mesh.uvs()[k]).collect(),
            indices,
        }
    }
}

/// Writes the welded mesh as Wavefront OBJ with normals and texture
/// coordinates, each line of `header` as a comment first. The texture
/// coordinates are `vt V U`: OBJ's t runs up the image, and a texture baked
/// upright (forehead at the top, face's right on the left) has U running up.
/// The file names the material `face` of `face.mtl`.
pub fn write_obj(mesh: &Mesh, header: &str, out: &mut impl Write) -> io::Result<()> {
    let part = ObjPart {
        name: "",
        material: OBJ_MATERIAL,
        positions: mesh.positions(),
        normals: mesh.normals(),
        uvs: mesh.uvs(),
        indices: mesh.indices(),
    };
    write_obj_parts(&[part], header, out)
}

/// A part of a [`write_obj_parts`] file: its own vertices (texture
/// coordinates may be left empty) and triangles, and its material's name.
#[derive(Clone, Copy, Debug)]
pub struct ObjPart<'a> {
    /// Written as an object (`o name`) where not empty.
    pub name: &'a str,
    pub material: &'a str,
    pub positions: &'a [[f32; 3]],
    pub normals: &'a [[f32; 3]],
    pub uvs: &'a [[f32; 2]],
    pub indices: &'a [u32],
}

/// Writes `parts` as one Wavefront OBJ, as [`write_obj`] writes a mesh:
/// each part an object with its material (of `face.mtl`), its vertices
/// numbered on from the parts before it.
pub fn write_obj_parts(parts: &[ObjPart<'_>], header: &str, out: &mut impl Write) -> io::Result<()> {
    for line in header.lines() {
        writeln!(out, "# {line}")?;
    }
    writeln!(out, "mtllib {OBJ_MATERIAL}.mtl")?;
    let (mut vertices, mut texcoords) = (0, 0);
    for part in parts {
        if !part.name.is_empty() {
            writeln!(out, "o {}", part.name)?;
        }
        writeln!(out, "usemtl {}", part.material)?;
        for p in part.positions {
            writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
        }
        for t in part.uvs {
            writeln!(out, "vt {} {}", t[1], t[0])?;
        }
        for n in part.normals {
            writeln!(out, "vn {} {} {}", n[0], n[1], n[2])?;
        }
        let textured = !part.uvs.is_empty();
        for t in part.indices.chunks_exact(3) {
            let corner = |i: u32| {
                let (v, t) = (vertices + i + 1, texcoords + i + 1);
                if textured {
                    format!("{v}/{t}/{v}")
                } else {
                    format!("{v}//{v}")
                }
            };
            writeln!(out, "f {} {} {}", corner(t[0]), corner(t[1]), corner(t[2]))?;
        }
        vertices += part.positions.len() as u32;
        texcoords += part.uvs.len() as u32;
    }
    Ok(())
}

/// A material of [`mtl_parts`]: its name, its colour (each of r, g, b in
/// [0, 1]) and its diffuse map, if any.
#[derive(Clone, Copy, Debug)]
pub struct ObjMaterial<'a> {
    pub name: &'a str,
    pub colour: [f32; 3],
    pub texture: Option<&'a str>,
}

/// The material library of a [`write_obj_parts`] file: each material
/// matte, its colour its `Kd`, its texture its `map_Kd`.
pub fn mtl_parts(materials: &[ObjMaterial<'_>]) -> Result<String, BadTextureName> {
    let mut out = format!("# pde-face materials, for the OBJ's mtllib {OBJ_MATERIAL}.mtl\n");
    for m in materials {
        let [r, g, b] = m.colour;
        out.push_str(&format!("newmtl {}\nKa 1 1 1\nKd {r} {g} {b}\nKs 0 0 0\nd 1\nillum 1\n", m.name));
        if let Some(name) = m.texture {
            out.push_str(&format!("map_Kd {}\n", checked_texture_name(name)?));
        }
    }
    Ok(out)
}

/// `name`, a texture's file name as a material library may hold it.
fn checked_texture_name(name: &str) -> Result<&str, BadTextureName> {
    if name.trim().is_empty() || name.chars().any(char::is_control) {
        return Err(BadTextureName(name.chars().map(|c| if c.is_control() { '\u{fffd}' } else { c }).collect()));
    }
    Ok(name)
}

/// The name of the material [`write_obj`]'s files use, and of the file
/// that holds it (`face.mtl`).
pub const OBJ_MATERIAL: &str = "face";

/// A texture's file name that a material library cannot hold: empty, or
/// with a line break or another control character (it would write a line
/// of its own). It holds the name with each control character shown as
/// U+FFFD, so that the message stays one line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the texture's file name \"{0}\" is empty or holds a control character")]
pub struct BadTextureName(pub String);

/// The material library that [`write_obj`]'s `mtllib face.mtl` names:
/// material `face`, white and matte, with `texture` (a file name or path
/// relative to the `.mtl`) as its diffuse map when given.
pub fn mtl(texture: Option<&str>) -> Result<String, BadTextureName> {
    mtl_parts(&[ObjMaterial { name: OBJ_MATERIAL, colour: [1.0; 3], texture }])
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::pde::test_curves::{smooth_chain, CurveShape};
    use crate::pde::{MeshOptions, Mesher, SolverOptions};

    fn small_mesh() -> Mesh {
        let curves = smooth_chain(7, 46, CurveShape::Wavy);
        let options = SolverOptions::default().placed(&curves);
        let mut m = Mesher::new(7, 46, &options, &MeshOptions::default().with_grid(4, 5)).unwrap();
        m.mesh(&curves).unwrap()
    }

    #[test]
    fn obj_has_one_line_per_vertex_attribute_and_triangle() {
        let mesh = small_mesh();
        let mut out = Vec::new();
        write_obj(&mesh, "a\nb", &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let count = |prefix: &str| text.lines().filter(|l| l.starts_with(prefix)).count();
        let vertices = (2 * 3 + 1) * 5;
        assert_eq!((count("# "), count("v "), count("vt "), count("vn ")), (2, vertices, vertices, vertices));
        assert_eq!(count("f "), 6 * 4 * 2);
        assert!(text.contains("\nf 1/1/1 2/2/2 7/7/7\n"), "the first triangle, 1-based");
    }

    #[test]
    fn the_material_is_the_one_the_obj_names_with_its_texture() {
        let mut obj = Vec::new();
        write_obj(&small_mesh(), "", &mut obj).unwrap();
        let obj = String::from_utf8(obj).unwrap();
        assert!(obj.lines().any(|l| l == "mtllib face.mtl") && obj.lines().any(|l| l == "usemtl face"));
        let with = mtl(Some("james.jpg")).unwrap();
        assert!(with.lines().any(|l| l == "newmtl face") && with.lines().any(|l| l == "map_Kd james.jpg"), "{with}");
        let without = mtl(None).unwrap();
        assert!(without.contains("newmtl face\n") && !without.contains("map_Kd"), "{without}");
        for bad in ["", "  ", "a.jpg\nmap_Bump evil.png", "tab\there.jpg"] {
            let err = mtl(Some(bad)).unwrap_err();
            assert_eq!(err, BadTextureName(bad.replace(['\n', '\t'], "\u{fffd}")));
            assert!(err.to_string().contains("is empty or holds a control character"), "{err}");
            assert_eq!(err.to_string().lines().count(), 1, "{err}");
        }
    }

    #[test]
    fn the_document_lists_every_patch_point_and_its_triangles() {
        let mesh = small_mesh();
        let doc = MeshDocument::new(&mesh);
        assert_eq!(doc.positions.len(), 2 * 4 * 5);
        // Patch 1's first row is patch 0's last: the same point, listed twice.
        assert_eq!(doc.positions[20 + 3], doc.positions[15 + 3]);
        assert_eq!(doc.indices.len(), 2 * 3 * 4 * 6);
        assert_eq!(*doc.indices.iter().max().unwrap() as usize, doc.positions.len() - 1);
    }
}
