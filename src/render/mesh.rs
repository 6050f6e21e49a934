//! Anti-aliased 2-D strokes and fills as triangles, in world units (metres), for the wheel pass.
//!
//! Stroke widths are in points: the vertex shader extrudes each stroke's quad in *pixels*, so lines
//! stay one crisp width at any zoom and any pixels-per-point, and the fragment shader fades the
//! outermost pixel for anti-aliasing. Fills are plain triangles (their edges are covered by an
//! outline stroke). No GPU types here, so geometry is testable without a device.

use bytemuck::{Pod, Zeroable};

/// One vertex of the wheel pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position in metres, relative to the mesh origin.
    pub pos: [f32; 2],
    /// Unit normal (world) along which a stroke vertex is pushed out; zero for fills.
    pub normal: [f32; 2],
    /// `[side, half_width]`: side ±1 of the stroke; half width in points (negative: a fill).
    pub extrude: [f32; 2],
    /// Premultiplied RGBA, 8 bits each (egui's `Color32` layout).
    pub color: [u8; 4],
}

/// A growing list of triangles. Positions are stored relative to `origin` so that `f32` keeps
/// sub-millimetre precision however far the wheel has rolled.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// World position (m) of the mesh's zero.
    pub origin: [f64; 2],
    /// Triangle list.
    pub vertices: Vec<Vertex>,
}

/// The fill marker in `Vertex::extrude[1]`.
const FILL: f32 = -1.0;

impl Mesh {
    /// An empty mesh around `origin`.
    pub fn new(origin: [f64; 2]) -> Self {
        Self {
            origin,
            vertices: Vec::new(),
        }
    }

    fn local(&self, p: [f64; 2]) -> [f32; 2] {
        [
            (p[0] - self.origin[0]) as f32,
            (p[1] - self.origin[1]) as f32,
        ]
    }

    /// A straight stroke from `a` to `b`, `width` points wide, with square caps.
    pub fn line(&mut self, a: [f64; 2], b: [f64; 2], width: f32, color: [u8; 4]) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        if !len.is_finite() || len <= 0.0 {
            return;
        }
        let n = [(-dy / len) as f32, (dx / len) as f32];
        let (pa, pb) = (self.local(a), self.local(b));
        let hw = 0.5 * width;
        let v = |pos, side: f32| Vertex {
            pos,
            normal: n,
            extrude: [side, hw],
            color,
        };
        let quad = [
            v(pa, -1.0),
            v(pa, 1.0),
            v(pb, 1.0),
            v(pa, -1.0),
            v(pb, 1.0),
            v(pb, -1.0),
        ];
        self.vertices.extend_from_slice(&quad);
    }

    /// A polyline through `points`.
    pub fn polyline(
        &mut self,
        points: impl IntoIterator<Item = [f64; 2]>,
        width: f32,
        color: [u8; 4],
    ) {
        let mut prev: Option<[f64; 2]> = None;
        for p in points {
            if let Some(q) = prev {
                self.line(q, p, width, color);
            }
            prev = Some(p);
        }
    }

    /// A circle outline of radius `radius` (m) around `centre`, as `segments` strokes.
    pub fn circle(
        &mut self,
        centre: [f64; 2],
        radius: f64,
        segments: usize,
        width: f32,
        color: [u8; 4],
    ) {
        let pts = (0..=segments).map(|i| {
            let a = std::f64::consts::TAU * i as f64 / segments as f64;
            [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
        });
        self.polyline(pts, width, color);
    }

    /// A filled disc (a triangle fan of `segments` triangles).
    pub fn disc(&mut self, centre: [f64; 2], radius: f64, segments: usize, color: [u8; 4]) {
        let c = self.local(centre);
        let fill = |pos| Vertex {
            pos,
            normal: [0.0; 2],
            extrude: [0.0, FILL],
            color,
        };
        for i in 0..segments {
            let a0 = std::f64::consts::TAU * i as f64 / segments as f64;
            let a1 = std::f64::consts::TAU * (i + 1) as f64 / segments as f64;
            let p0 = self.local([centre[0] + radius * a0.cos(), centre[1] + radius * a0.sin()]);
            let p1 = self.local([centre[0] + radius * a1.cos(), centre[1] + radius * a1.sin()]);
            self.vertices
                .extend_from_slice(&[fill(c), fill(p0), fill(p1)]);
        }
    }

    /// A filled axis-aligned rectangle.
    pub fn rect(&mut self, min: [f64; 2], max: [f64; 2], color: [u8; 4]) {
        let fill = |pos| Vertex {
            pos,
            normal: [0.0; 2],
            extrude: [0.0, FILL],
            color,
        };
        let (a, b) = (self.local(min), self.local(max));
        let (c, d) = ([b[0], a[1]], [a[0], b[1]]);
        self.vertices
            .extend_from_slice(&[fill(a), fill(c), fill(b), fill(a), fill(b), fill(d)]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strokes_are_quads_with_unit_normals_and_degenerate_ones_vanish() {
        let mut m = Mesh::new([100.0, 0.0]);
        m.line([100.0, 0.0], [103.0, 4.0], 2.0, [255; 4]);
        assert_eq!(m.vertices.len(), 6);
        let n = m.vertices[0].normal;
        assert!(((n[0] * n[0] + n[1] * n[1]) - 1.0).abs() < 1e-6);
        assert!((n[0] + 0.8).abs() < 1e-6 && (n[1] - 0.6).abs() < 1e-6);
        assert_eq!(m.vertices[2].pos, [3.0, 4.0]);
        m.line([1.0, 1.0], [1.0, 1.0], 2.0, [255; 4]);
        m.line([1.0, 1.0], [f64::NAN, 1.0], 2.0, [255; 4]);
        assert_eq!(m.vertices.len(), 6);
        m.circle([0.0, 0.0], 1.0, 32, 1.0, [255; 4]);
        assert_eq!(m.vertices.len(), 6 + 32 * 6);
        m.disc([0.0, 0.0], 1.0, 16, [255; 4]);
        assert_eq!(m.vertices.len(), 6 + 32 * 6 + 16 * 3);
    }
}
