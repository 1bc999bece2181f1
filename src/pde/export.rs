//! Writing meshes out: Wavefront OBJ (welded) and the JSON mesh document
//! (unwelded, so that a point is found by its patch and grid index).

use std::io::{self, Write};

use serde::Serialize;

use crate::pde::mesh::push_grid_triangles;
use crate::pde::Mesh;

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
    for line in header.lines() {
        writeln!(out, "# {line}")?;
    }
    writeln!(out, "mtllib face.mtl\nusemtl face")?;
    for p in mesh.positions() {
        writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
    }
    for t in mesh.uvs() {
        writeln!(out, "vt {} {}", t[1], t[0])?;
    }
    for n in mesh.normals() {
        writeln!(out, "vn {} {} {}", n[0], n[1], n[2])?;
    }
    for t in mesh.indices().chunks_exact(3) {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
    }
    Ok(())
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
        let mut m = Mesher::new(7, 46, &SolverOptions::default(), &MeshOptions::default().with_grid(4, 5)).unwrap();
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
