//! The wgpu side of the wheel view: one pipeline kept in egui-wgpu's callback resources and a
//! small per-frame [`WheelCallback`] carrying that frame's mesh.
//!
//! The callback draws in *screen* pixels: it resets the viewport to the whole target and maps
//! world → pixels itself from the unclamped rectangle it was given. egui clamps a callback's
//! default viewport to the screen, which would squash the picture when its panel is partly
//! scrolled off screen; egui's scissor (the clip rectangle) still does the clipping.

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use wgpu::util::DeviceExt as _;

use super::mesh::{Mesh, Vertex};

/// The uniform block of `shader.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct Uniforms {
    origin_px: [f32; 2],
    px_per_m: f32,
    pixels_per_point: f32,
    screen_px: [f32; 2],
    pad: [f32; 2],
}

/// GPU buffers of one callback id.
struct Slot {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    capacity: usize,
    count: u32,
}

/// The pipeline and per-id buffers, stored once in the renderer's callback resources.
pub struct WheelPipeline {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    slots: HashMap<u64, Slot>,
}

impl WheelPipeline {
    /// Create the pipeline for `render_state` and register it; call once at start-up.
    pub fn register(render_state: &egui_wgpu::RenderState) {
        let device = &render_state.device;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("tirelab wheel shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tirelab wheel uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("tirelab wheel layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Unorm8x4
        ];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("tirelab wheel pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<Vertex>() as wgpu::BufferAddress,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: render_state.target_format,
                    blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(Self {
                pipeline,
                layout,
                slots: HashMap::new(),
            });
    }

    fn slot(&mut self, device: &wgpu::Device, id: u64, needed: usize) -> &mut Slot {
        let layout = &self.layout;
        let fresh = |capacity: usize| {
            let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("tirelab wheel uniforms"),
                contents: bytemuck::bytes_of(&Uniforms::default()),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            });
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("tirelab wheel bind group"),
                layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                }],
            });
            let vertices = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("tirelab wheel vertices"),
                size: (capacity * size_of::<Vertex>()) as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            Slot {
                uniforms,
                bind_group,
                vertices,
                capacity,
                count: 0,
            }
        };
        let slot = self
            .slots
            .entry(id)
            .or_insert_with(|| fresh(needed.next_power_of_two().max(1024)));
        if slot.capacity < needed {
            *slot = fresh(needed.next_power_of_two());
        }
        slot
    }
}

/// Where the world sits in the callback's rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World point (m) at the rectangle's bottom-left corner.
    pub world_min: [f64; 2],
    /// Scale in points per metre (equal in x and y: true scale).
    pub points_per_m: f64,
}

/// One frame of the wheel view.
pub struct WheelCallback {
    /// Distinguishes several wheel views in one frame.
    pub id: u64,
    /// The callback's rectangle in points (may extend beyond the screen).
    pub rect: egui::Rect,
    /// World → rectangle.
    pub camera: Camera,
    /// What to draw.
    pub mesh: Mesh,
}

impl WheelCallback {
    /// The paint callback for `painter`.
    pub fn into_shape(self) -> egui::Shape {
        let rect = self.rect;
        egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(rect, self))
    }
}

impl CallbackTrait for WheelCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(pipe) = resources.get_mut::<WheelPipeline>() else {
            return Vec::new();
        };
        let ppp = screen.pixels_per_point;
        let px_per_m = (self.camera.points_per_m * f64::from(ppp)) as f32;
        let origin_pt = [
            f64::from(self.rect.min.x)
                + (self.mesh.origin[0] - self.camera.world_min[0]) * self.camera.points_per_m,
            f64::from(self.rect.max.y)
                - (self.mesh.origin[1] - self.camera.world_min[1]) * self.camera.points_per_m,
        ];
        let uniforms = Uniforms {
            origin_px: [
                (origin_pt[0] * f64::from(ppp)) as f32,
                (origin_pt[1] * f64::from(ppp)) as f32,
            ],
            px_per_m,
            pixels_per_point: ppp,
            screen_px: [
                screen.size_in_pixels[0] as f32,
                screen.size_in_pixels[1] as f32,
            ],
            pad: [0.0; 2],
        };
        let slot = pipe.slot(device, self.id, self.mesh.vertices.len());
        queue.write_buffer(&slot.uniforms, 0, bytemuck::bytes_of(&uniforms));
        if !self.mesh.vertices.is_empty() {
            queue.write_buffer(&slot.vertices, 0, bytemuck::cast_slice(&self.mesh.vertices));
        }
        slot.count = self.mesh.vertices.len() as u32;
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let Some(pipe) = resources.get::<WheelPipeline>() else {
            return;
        };
        let Some(slot) = pipe.slots.get(&self.id) else {
            return;
        };
        if slot.count == 0 {
            return;
        }
        let [w, h] = info.screen_size_px;
        render_pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        render_pass.set_pipeline(&pipe.pipeline);
        render_pass.set_bind_group(0, &slot.bind_group, &[]);
        render_pass.set_vertex_buffer(0, slot.vertices.slice(..));
        render_pass.draw(0..slot.count, 0..1);
    }
}
