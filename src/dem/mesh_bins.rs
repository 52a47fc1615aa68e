//! Binning of a mesh's triangles for the candidate search: a uniform grid
//! over the mesh, each cell listing (in triangle order) every triangle
//! whose bounding box, grown by the search reach, overlaps it. A triangle
//! within the reach of a point then lies in the point's own cell's list,
//! so the search tests those triangles only and finds exactly what a test
//! of every triangle finds, in the same order.
//!
//! Buffers are reused: after the first builds, a rebuild allocates only
//! when the grid or its lists outgrow every earlier one.

use super::Vec3;
use super::contact::sphere_triangle::Triangle;

/// The most cells the grid may have; a larger mesh gets larger cells.
const MAX_CELLS: usize = 1 << 16;

/// Triangles binned by the cells their grown bounding boxes overlap.
#[derive(Debug, Clone, Default)]
pub struct TriangleBins {
    origin: Vec3,
    /// Cell edge [m] and cells per axis.
    edge: f64,
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` indexes `items` for cell c.
    start: Vec<u32>,
    cursor: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleBins {
    /// Bin `triangles` for searches within `reach` [m] of a point.
    pub fn build(&mut self, triangles: &[Triangle], reach: f64) {
        let (mut lo, mut hi) = (Vec3::new(f64::MAX, f64::MAX, f64::MAX), Vec3::new(f64::MIN, f64::MIN, f64::MIN));
        for c in triangles.iter().flat_map(|t| t.corners) {
            (lo.x, lo.y, lo.z) = (lo.x.min(c.x), lo.y.min(c.y), lo.z.min(c.z));
            (hi.x, hi.y, hi.z) = (hi.x.max(c.x), hi.y.max(c.y), hi.z.max(c.z));
        }
        self.start.clear();
        self.items.clear();
        if triangles.is_empty() {
            self.dims = [0; 3];
            return;
        }
        let grow = Vec3::new(reach, reach, reach);
        (lo, hi) = (lo - grow, hi + grow);
        let span = hi - lo;
        let mut edge = (2.0 * reach).max(1e-12 * span.x.max(span.y).max(span.z)).max(f64::MIN_POSITIVE);
        let cells = |edge: f64| [span.x, span.y, span.z].map(|s| ((s / edge).floor() as usize + 1).max(1));
        let mut dims = cells(edge);
        while dims.iter().product::<usize>() > MAX_CELLS {
            edge *= 1.26;
            dims = cells(edge);
        }
        (self.origin, self.edge, self.dims) = (lo, edge, dims);
        let n = dims.iter().product::<usize>();
        // Count per cell, then fill each cell from its start in triangle order.
        let mut start = std::mem::take(&mut self.start);
        start.resize(n + 1, 0);
        for t in triangles {
            self.visit(t, reach, |c| start[c + 1] += 1);
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let (mut cursor, mut items) = (std::mem::take(&mut self.cursor), std::mem::take(&mut self.items));
        items.resize(start[n] as usize, 0);
        cursor.clear();
        cursor.extend_from_slice(&start[..n]);
        for (k, t) in triangles.iter().enumerate() {
            self.visit(t, reach, |c| {
                items[cursor[c] as usize] = k as u32;
                cursor[c] += 1;
            });
        }
        (self.start, self.cursor, self.items) = (start, cursor, items);
    }

    /// The triangles that may lie within the reach of `x`, in triangle order.
    pub fn near(&self, x: Vec3) -> &[u32] {
        match self.cell_of(x) {
            Some(c) => &self.items[self.start[c] as usize..self.start[c + 1] as usize],
            None => &[],
        }
    }

    fn axis(&self, v: f64, o: f64, d: usize) -> Option<usize> {
        let i = ((v - o) / self.edge).floor();
        (i >= 0.0 && (i as usize) < d).then_some(i as usize)
    }

    fn cell_of(&self, x: Vec3) -> Option<usize> {
        let [dx, dy, dz] = self.dims;
        let (i, j, k) = (self.axis(x.x, self.origin.x, dx)?, self.axis(x.y, self.origin.y, dy)?, self.axis(x.z, self.origin.z, dz)?);
        Some((k * dy + j) * dx + i)
    }

    /// Call `f` with every cell the grown bounding box of `t` overlaps.
    fn visit(&self, t: &Triangle, reach: f64, mut f: impl FnMut(usize)) {
        let [a, b, c] = t.corners;
        let (lo, hi) = (
            Vec3::new(a.x.min(b.x).min(c.x) - reach, a.y.min(b.y).min(c.y) - reach, a.z.min(b.z).min(c.z) - reach),
            Vec3::new(a.x.max(b.x).max(c.x) + reach, a.y.max(b.y).max(c.y) + reach, a.z.max(b.z).max(c.z) + reach),
        );
        let clamp = |v: f64, o: f64, d: usize| (((v - o) / self.edge).floor().max(0.0) as usize).min(d - 1);
        let [dx, dy, dz] = self.dims;
        for k in clamp(lo.z, self.origin.z, dz)..=clamp(hi.z, self.origin.z, dz) {
            for j in clamp(lo.y, self.origin.y, dy)..=clamp(hi.y, self.origin.y, dy) {
                for i in clamp(lo.x, self.origin.x, dx)..=clamp(hi.x, self.origin.x, dx) {
                    f((k * dy + j) * dx + i);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::contact::sphere_triangle;
    use rand::{Rng, SeedableRng};

    /// The bins find exactly the triangles a test of every triangle finds,
    /// in the same order, for points inside, at the edge of and outside
    /// a mesh of many small triangles.
    #[test]
    fn the_bins_find_what_testing_every_triangle_finds() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let mut v = || Vec3::new(rng.random::<f64>() * 1e-2, rng.random::<f64>() * 1e-2, rng.random::<f64>() * 2e-3);
        let tris: Vec<Triangle> = (0..400)
            .filter_map(|_| {
                let a = v();
                let d = Vec3::new(5e-4, 0.0, 1e-4);
                let e = Vec3::new(0.0, 4e-4, -2e-4);
                Triangle::new(a, a + d, a + e).ok()
            })
            .collect();
        let reach = 2.2e-4;
        let mut bins = TriangleBins::default();
        bins.build(&tris, reach);
        let mut found = 0;
        for _ in 0..3000 {
            let x = v() * 1.2 - Vec3::new(1e-3, 1e-3, 2e-4);
            let all: Vec<u32> = (0..tris.len() as u32).filter(|&t| sphere_triangle::geometry(x, reach, &tris[t as usize]).is_some()).collect();
            let binned: Vec<u32> = bins.near(x).iter().copied().filter(|&t| sphere_triangle::geometry(x, reach, &tris[t as usize]).is_some()).collect();
            assert_eq!(binned, all);
            found += all.len();
        }
        assert!(found > 500, "the points reach triangles: {found}");
        assert!(bins.near(Vec3::new(1.0, 1.0, 1.0)).is_empty());
    }
}
