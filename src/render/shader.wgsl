// The wheel pass: world (metres) → pixels → clip space, strokes extruded in pixels.

struct Uniforms {
    // pixel position of the mesh origin, pixels per metre, pixels per point
    origin_px: vec2<f32>,
    px_per_m: f32,
    pixels_per_point: f32,
    // the whole render target in pixels (the viewport is reset to it)
    screen_px: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) pos: vec2<f32>,
    @location(1) normal: vec2<f32>,
    @location(2) extrude: vec2<f32>,
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    // signed distance across a stroke and its half width, in pixels (half width < 0: a fill)
    @location(1) across: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    // world y is up, pixel y is down
    var px = u.origin_px + vec2<f32>(v.pos.x, -v.pos.y) * u.px_per_m;
    var across = vec2<f32>(0.0, -1.0);
    if (v.extrude.y >= 0.0) {
        let half_px = max(v.extrude.y * u.pixels_per_point, 0.5);
        // one extra pixel of fringe for the anti-aliased edge
        let reach = half_px + 1.0;
        px = px + vec2<f32>(v.normal.x, -v.normal.y) * v.extrude.x * reach;
        across = vec2<f32>(v.extrude.x * reach, half_px);
    }
    var out: VertexOut;
    let ndc = px / u.screen_px * 2.0 - vec2<f32>(1.0, 1.0);
    out.position = vec4<f32>(ndc.x, -ndc.y, 0.0, 1.0);
    out.color = v.color;
    out.across = across;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var coverage = 1.0;
    if (in.across.y >= 0.0) {
        coverage = clamp(in.across.y + 0.5 - abs(in.across.x), 0.0, 1.0);
    }
    // premultiplied alpha, like egui
    return in.color * coverage;
}
