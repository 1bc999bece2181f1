//! A textured triangle mesh: the scan a face model is made from.

use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};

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
        if uvs.is_empty() {
            return Err(ImportError::NoTextureCoordinates { path });
        }
        if triangles.is_empty() || positions.is_empty() {
            return Err(ImportError::EmptyMesh { path });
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
        Ok(Self { positions, uvs, triangles, texture })
    }

    /// Reads a Wavefront OBJ with texture coordinates (polygons are
    /// triangulated; all objects in the file are merged).
    pub fn from_obj(path: &Path) -> Result<Self, ImportError> {
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, materials) = tobj::load_obj(path, &options)
            .map_err(|e| ImportError::Mesh { path: path.to_path_buf(), message: e.to_string() })?;
        let (mut positions, mut uvs, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
        for model in &models {
            let mesh = &model.mesh;
            let base = positions.len() as u32;
            let vertices = mesh.positions.len() / 3;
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

    /// The scan with every vertex mapped by `f` (texture coordinates kept).
    pub fn map_positions(&self, f: impl Fn(DVec3) -> DVec3) -> Self {
        Self { positions: self.positions.iter().map(|&p| f(p)).collect(), ..self.clone() }
    }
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
    fn a_mesh_without_texture_coordinates_is_refused() {
        let path = write("bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        assert!(matches!(Scan::from_obj(&path), Err(ImportError::NoTextureCoordinates { .. })));
    }

    #[test]
    fn a_missing_file_and_an_empty_mesh_say_so() {
        let err = Scan::from_obj(Path::new("/no/such/scan.obj")).unwrap_err();
        assert!(matches!(err, ImportError::Mesh { .. }) && err.to_string().contains("/no/such/scan.obj"), "{err}");
        let path = write("empty.obj", "# nothing\n");
        assert!(matches!(
            Scan::from_obj(&path),
            Err(ImportError::NoTextureCoordinates { .. } | ImportError::EmptyMesh { .. })
        ));
    }
}
