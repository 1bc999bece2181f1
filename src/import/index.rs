//! Geometric queries on a scan: rays and nearest points, through parry's
//! bounding-volume hierarchy.

use glam::{DVec2, DVec3};
use parry3d_f64::query::Ray;
use parry3d_f64::shape::{CompositeShapeRef, TriMesh};

use crate::import::Scan;

/// A point on the scan: where, on which triangle, at which texture
/// coordinate, and the scan's own normal there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanPoint {
    pub position: DVec3,
    pub triangle: u32,
    pub uv: DVec2,
    /// The scan's unit normal: its area-weighted vertex normals (summed
    /// over the vertices at one place, [`Scan::places`]) interpolated
    /// barycentrically, with the sign of the triangles' winding (zero
    /// where they cancel).
    pub normal: DVec3,
}

/// A scan (already in the face's frame) with its search structure.
pub struct ScanIndex<'a> {
    scan: &'a Scan,
    mesh: TriMesh,
    /// Area-weighted vertex normals (not normalised).
    normals: Vec<DVec3>,
}

impl<'a> ScanIndex<'a> {
    pub fn new(scan: &'a Scan) -> Self {
        let mesh = TriMesh::new(scan.positions().to_vec(), scan.triangles().to_vec())
            .expect("a Scan is checked to have triangles with valid indices");
        // Vertices at one place share a normal: a scan splits a vertex where
        // its texture coordinates jump, not where its surface turns.
        let (place, count) = scan.places();
        let mut sums = vec![DVec3::ZERO; count];
        for t in scan.triangles() {
            let [a, b, c] = t.map(|i| scan.positions()[i as usize]);
            // Twice the triangle's area, along its normal.
            let n = (b - a).cross(c - a);
            for &i in t {
                sums[place[i as usize]] += n;
            }
        }
        let normals = place.iter().map(|&k| sums[k]).collect();
        Self { scan, mesh, normals }
    }

    /// The first scan point on the ray `origin + t dir`, `0 ≤ t ≤ max`.
    pub fn first_hit(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<ScanPoint> {
        let ray = Ray::new(origin, dir);
        let (triangle, hit) = CompositeShapeRef(&self.mesh).cast_local_ray_and_get_normal(&ray, max, false)?;
        Some(self.point_on(triangle, origin + dir * hit.time_of_impact))
    }

    /// The scan point nearest to `p`.
    pub fn nearest(&self, p: DVec3) -> ScanPoint {
        let (triangle, projection, _) = CompositeShapeRef(&self.mesh)
            .project_local_point_and_get_location(p, f64::MAX, false)
            .expect("a scan has triangles");
        self.point_on(triangle, projection.point)
    }

    /// The point `p` (on or next to triangle t), with the triangle's texture
    /// coordinate interpolated barycentrically there.
    fn point_on(&self, t: u32, p: DVec3) -> ScanPoint {
        let [a, b, c] = self.scan.triangles()[t as usize].map(|i| i as usize);
        let (pa, pb, pc) = (self.scan.positions()[a], self.scan.positions()[b], self.scan.positions()[c]);
        let (e1, e2, d) = (pb - pa, pc - pa, p - pa);
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (d1, d2) = (d.dot(e1), d.dot(e2));
        let det = d11 * d22 - d12 * d12;
        let (wb, wc) =
            if det.abs() > 0.0 { ((d22 * d1 - d12 * d2) / det, (d11 * d2 - d12 * d1) / det) } else { (0.0, 0.0) };
        let uvs = self.scan.uvs();
        let uv = uvs[a] * (1.0 - wb - wc) + uvs[b] * wb + uvs[c] * wc;
        let n = &self.normals;
        let normal = (n[a].normalize_or_zero() * (1.0 - wb - wc)
            + n[b].normalize_or_zero() * wb
            + n[c].normalize_or_zero() * wc)
            .normalize_or_zero();
        ScanPoint { position: p, triangle: t, uv, normal }
    }
}
