//! The wheel view's picture (Fig. 6): wheels rolling along their ground lines at true scale, with
//! spokes, distance markers and the rim point's trace. Pure geometry from the time series.

use super::mesh::Mesh;
use super::wheel_pass::Camera;
use crate::sim::Series;

/// Spokes per wheel.
const SPOKES: usize = 6;
/// Segments of a circle.
const CIRCLE_SEGMENTS: usize = 72;
/// Most points of one drawn trace (the run is thinned evenly beyond that).
const TRACE_POINTS_MAX: usize = 4000;
/// Vertical space per lane, in wheel radii.
const LANE_HEIGHT_RADII: f64 = 3.0;
/// Widest stretch of road shown at once (m); beyond it the camera follows the wheels.
const VIEW_WIDTH_MAX: f64 = 12.0;
/// Narrowest stretch of road shown (m).
const VIEW_WIDTH_MIN: f64 = 1.5;

/// The colours of the picture (premultiplied RGBA).
#[derive(Clone, Copy, Debug)]
pub struct Palette {
    /// Ground line and distance ticks.
    pub ground: [u8; 4],
    /// Tire.
    pub tire: [u8; 4],
    /// Rim disc.
    pub rim: [u8; 4],
    /// Spokes and hub.
    pub spokes: [u8; 4],
}

/// One wheel to draw, on its own lane.
pub struct Lane<'a> {
    /// Its run.
    pub series: &'a Series,
    /// Its trace colour.
    pub color: [u8; 4],
}

/// What the egui side needs to label the picture.
#[derive(Clone, Debug, Default)]
pub struct Layout {
    /// World → rectangle.
    pub camera: Option<Camera>,
    /// Distance markers: world position of the tick's foot and its label (m).
    pub markers: Vec<([f64; 2], f64)>,
    /// Per lane: the world position for its label, and the wheel centre now.
    pub lanes: Vec<([f64; 2], [f64; 2])>,
}

/// Build the mesh for `lanes` at time `t` in a rectangle of `size` points.
pub fn build(
    lanes: &[Lane<'_>],
    t: f64,
    r: f64,
    size: [f64; 2],
    palette: &Palette,
) -> (Mesh, Layout) {
    let mut layout = Layout::default();
    let drawable = size[0] > 0.0 && size[1] > 0.0 && r > 0.0;
    if lanes.is_empty() || !drawable {
        return (Mesh::default(), layout);
    }
    let lane_h = LANE_HEIGHT_RADII * r;
    // the stretch of road: the whole run if it fits, else a window following the wheels
    let x_end = lanes
        .iter()
        .filter_map(|l| l.series.x.last().copied())
        .fold(0.0f64, f64::max)
        .max(0.0);
    let x_now: Vec<f64> = lanes.iter().map(|l| l.series.at(&l.series.x, t)).collect();
    let margin = 1.5 * r;
    let full = (x_end + 2.0 * margin).clamp(VIEW_WIDTH_MIN, f64::INFINITY);
    let world_h = lane_h * lanes.len() as f64;
    let aspect = size[0] / size[1];
    let mut width = full.min(VIEW_WIDTH_MAX).max(world_h * aspect.min(1.0));
    width = width.max(VIEW_WIDTH_MIN);
    let lead = x_now.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let x_min = if full <= width {
        -margin
    } else {
        (lead + margin - width).max(-margin)
    };
    let points_per_m = (size[0] / width).min(size[1] / world_h);
    // centre vertically when the road is the limiting dimension
    let used_h = size[1] / points_per_m;
    let y_min = -0.5 * (used_h - world_h) - 0.35 * r;
    let camera = Camera {
        world_min: [x_min, y_min],
        points_per_m,
    };
    layout.camera = Some(camera);
    let x_max = x_min + size[0] / points_per_m;

    let mut mesh = Mesh::new([x_min, 0.0]);
    // distance markers every 0.5 m (major every metre; every 2 m when the road is long)
    let step = if x_max - x_min > 8.0 { 1.0 } else { 0.5 };
    let first = (x_min / step).ceil() as i64;
    let last = (x_max / step).floor() as i64;
    for (k, lane) in lanes.iter().enumerate() {
        let y0 = world_h - (k as f64 + 1.0) * lane_h + 0.35 * r;
        mesh.line([x_min, y0], [x_max, y0], 1.5, palette.ground);
        for i in first..=last {
            let x = i as f64 * step;
            let major = (x / (2.0 * step)).fract().abs() < 1e-9 || step >= 1.0;
            let depth = if major { 0.18 * r } else { 0.1 * r };
            mesh.line([x, y0], [x, y0 - depth], 1.0, palette.ground);
            if major && k + 1 == lanes.len() {
                layout.markers.push(([x, y0 - depth], x));
            }
        }
        let s = lane.series;
        // the rim point's trace up to t
        let n = s.t.partition_point(|&ti| ti <= t).max(1).min(s.len());
        let stride = n.div_ceil(TRACE_POINTS_MAX).max(1);
        let trace = (0..n)
            .step_by(stride)
            .chain(std::iter::once(n - 1))
            .map(|i| [s.x_p[i], y0 + s.y_p[i]]);
        mesh.polyline(trace, 1.5, lane.color);
        // the wheel now
        let x = s.at(&s.x, t);
        let phi = s.at(&s.phi, t);
        let centre = [x, y0 + r];
        mesh.disc(centre, r, CIRCLE_SEGMENTS, palette.tire);
        mesh.disc(centre, 0.78 * r, CIRCLE_SEGMENTS, palette.rim);
        for k in 0..SPOKES {
            let a = -std::f64::consts::FRAC_PI_2 - phi
                + std::f64::consts::TAU * k as f64 / SPOKES as f64;
            let tip = [
                centre[0] + 0.78 * r * a.cos(),
                centre[1] + 0.78 * r * a.sin(),
            ];
            mesh.line(centre, tip, 2.0, palette.spokes);
        }
        mesh.circle(centre, r, CIRCLE_SEGMENTS, 1.5, palette.spokes);
        mesh.disc(centre, 0.12 * r, 24, palette.spokes);
        // the rim point itself (started at the contact point)
        let a = -std::f64::consts::FRAC_PI_2 - phi;
        let rim_point = [centre[0] + r * a.cos(), centre[1] + r * a.sin()];
        mesh.disc(rim_point, 0.1 * r, 20, lane.color);
        mesh.circle(rim_point, 0.1 * r, 20, 1.0, palette.spokes);
        layout.lanes.push(([x_min, y0 + lane_h - 0.4 * r], centre));
    }
    (mesh, layout)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rolling(r: f64) -> Series {
        // pure rolling at 10 m/s for 0.3 s
        let t: Vec<f64> = (0..=300).map(|i| f64::from(i) * 1e-3).collect();
        let x: Vec<f64> = t.iter().map(|t| 10.0 * t).collect();
        let phi: Vec<f64> = x.iter().map(|x| x / r).collect();
        let x_p = x.iter().zip(&phi).map(|(x, p)| x - r * p.sin()).collect();
        let y_p = phi.iter().map(|p| r - r * p.cos()).collect();
        Series {
            t,
            x,
            phi,
            x_p,
            y_p,
            ..Series::default()
        }
    }

    #[test]
    fn the_whole_run_fits_and_the_wheel_sits_on_its_ground() {
        let r = 0.25;
        let s = rolling(r);
        let palette = Palette {
            ground: [1; 4],
            tire: [2; 4],
            rim: [3; 4],
            spokes: [4; 4],
        };
        let lanes = [
            Lane {
                series: &s,
                color: [9; 4],
            },
            Lane {
                series: &s,
                color: [8; 4],
            },
        ];
        let (mesh, layout) = build(&lanes, 0.3, r, [800.0, 400.0], &palette);
        assert!(!mesh.vertices.is_empty());
        let cam = layout.camera.expect("camera");
        let x_max = cam.world_min[0] + 800.0 / cam.points_per_m;
        assert!(cam.world_min[0] <= -r && x_max >= 3.0 + r, "{cam:?}");
        assert_eq!(layout.lanes.len(), 2);
        assert!((layout.lanes[0].1[0] - 3.0).abs() < 1e-9);
        // the markers are labelled in metres and lie on the road shown
        assert!(layout.markers.iter().any(|(_, m)| (*m - 3.0).abs() < 1e-9));
        let (empty, l) = build(&[], 0.0, r, [800.0, 400.0], &palette);
        assert!(empty.vertices.is_empty() && l.camera.is_none());
    }
}
