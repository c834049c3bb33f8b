//! The wgpu renderer: one pipeline, instanced unit solids, the ground mesh, a depth buffer.
//! It draws into any texture view: a browser canvas's current texture, or an offscreen
//! texture whose pixels can be read back (image tests, PNG export).

use bytemuck::{Pod, Zeroable};
use carausius_sim::Terrain;
use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::mesh::{self, MeshData, Vertex};
use crate::scene::{BACKGROUND, BESIDE, GROUND_COLOUR, Scene, Shape};

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct CameraUniform {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Instance {
    model: [[f32; 4]; 4],
    colour: [f32; 4],
}

struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl Mesh {
    /// Uploads with `write_buffer` rather than mapped-at-creation buffers: some WebGPU
    /// implementations refuse large mapped-at-creation buffers.
    fn new(device: &wgpu::Device, queue: &wgpu::Queue, data: &MeshData, label: &str) -> Mesh {
        let upload = |bytes: &[u8], usage: wgpu::BufferUsages| {
            let size = (bytes.len() as u64).div_ceil(wgpu::COPY_BUFFER_ALIGNMENT)
                * wgpu::COPY_BUFFER_ALIGNMENT;
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut padded = bytes.to_vec();
            padded.resize(size as usize, 0);
            queue.write_buffer(&buffer, 0, &padded);
            buffer
        };
        Mesh {
            vertices: upload(
                bytemuck::cast_slice(&data.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            indices: upload(
                bytemuck::cast_slice(&data.indices),
                wgpu::BufferUsages::INDEX,
            ),
            count: data.indices.len() as u32,
        }
    }
}

/// The ground mesh and what it was built for.
struct Ground {
    mesh: Mesh,
    centre: f32,
    y: (f32, f32),
    terrain: Terrain,
}

/// Draws scenes.
pub struct Renderer {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    camera_buffer: wgpu::Buffer,
    camera_group: wgpu::BindGroup,
    cylinder: Mesh,
    cone: Mesh,
    sphere: Mesh,
    /// The ground under the insect, and in compare mode under the second one.
    ground: [Option<Ground>; 2],
    instances: wgpu::Buffer,
    capacity: usize,
    depth: Option<(wgpu::TextureView, u32, u32)>,
}

impl Renderer {
    /// A renderer drawing into textures of `format`.
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shader.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let camera_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("camera"),
            size: std::mem::size_of::<CameraUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("camera"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let camera_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("camera"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: camera_buffer.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        };
        let instance_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Instance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &wgpu::vertex_attr_array![
                2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4
            ],
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("scene"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(vertex_layout), Some(instance_layout)],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let capacity = 128;
        let instances = Self::instance_buffer(&device, capacity);
        Renderer {
            cylinder: Mesh::new(&device, &queue, &mesh::cylinder(16), "cylinder"),
            cone: Mesh::new(&device, &queue, &mesh::cone(12), "cone"),
            sphere: Mesh::new(&device, &queue, &mesh::sphere(10, 16), "sphere"),
            ground: [None, None],
            instances,
            capacity,
            depth: None,
            device,
            queue,
            format,
            pipeline,
            camera_buffer,
            camera_group,
        }
    }

    fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("instances"),
            size: (capacity * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Draws `scene` seen by `camera` into `target`, an image `width` × `height` pixels.
    pub fn render(
        &mut self,
        target: &wgpu::TextureView,
        width: u32,
        height: u32,
        scene: &Scene,
        camera: &Camera,
    ) {
        let (width, height) = (width.max(1), height.max(1));
        // A's ground, and in compare mode B's beside it (in B's own coordinates, drawn moved
        // by BESIDE), split halfway between the two so that they never overlap.
        let w = mesh::GROUND_HALF_WIDTH;
        let split = BESIDE.y * 0.5;
        match &scene.beside {
            None => {
                // Across, centred on the insect to 50 mm (it leaves y = 0 when it turns).
                let cy = (scene.focus.y / 50.0).round() * 50.0;
                self.prepare_ground(0, &scene.terrain, scene.focus.x, (cy - w, cy + w));
                self.ground[1] = None;
            }
            Some(b) => {
                self.prepare_ground(0, &scene.terrain, scene.focus.x, (split, w));
                self.prepare_ground(1, b, scene.focus.x - BESIDE.x, (-w, -split));
            }
        }
        let depth = self.depth_view(width, height);
        let eye = camera.eye();
        let uniform = CameraUniform {
            view_proj: camera
                .view_projection(width as f32 / height as f32)
                .to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            light: Vec3::new(0.4, -0.5, 1.0).extend(0.0).to_array(),
        };
        self.queue
            .write_buffer(&self.camera_buffer, 0, bytemuck::bytes_of(&uniform));

        // Instances: the ground first, then each shape's parts in turn.
        const SHAPES: [Shape; 3] = [Shape::Cylinder, Shape::Cone, Shape::Sphere];
        let mut data = Vec::with_capacity(scene.parts.len() + 2);
        for model in [Mat4::IDENTITY, Mat4::from_translation(BESIDE)] {
            data.push(Instance {
                model: model.to_cols_array_2d(),
                colour: [GROUND_COLOUR[0], GROUND_COLOUR[1], GROUND_COLOUR[2], 0.0],
            });
        }
        let mut ranges = [0..0, 0..0, 0..0];
        for (shape, range) in SHAPES.iter().zip(&mut ranges) {
            let start = data.len() as u32;
            data.extend(
                scene
                    .parts
                    .iter()
                    .filter(|p| p.shape == *shape)
                    .map(|p| Instance {
                        model: p.model.to_cols_array_2d(),
                        colour: p.colour,
                    }),
            );
            *range = start..data.len() as u32;
        }
        if data.len() > self.capacity {
            self.capacity = data.len().next_power_of_two();
            self.instances = Self::instance_buffer(&self.device, self.capacity);
        }
        self.queue
            .write_buffer(&self.instances, 0, bytemuck::cast_slice(&data));

        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: BACKGROUND[0],
                            g: BACKGROUND[1],
                            b: BACKGROUND[2],
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.camera_group, &[]);
            pass.set_vertex_buffer(1, self.instances.slice(..));
            let [cylinders, cones, spheres] = ranges;
            let draws = [
                (self.ground[0].as_ref().map(|g| &g.mesh), 0..1),
                (self.ground[1].as_ref().map(|g| &g.mesh), 1..2),
                (Some(&self.cylinder), cylinders),
                (Some(&self.cone), cones),
                (Some(&self.sphere), spheres),
            ];
            for (mesh, range) in draws {
                let Some(mesh) = mesh else { continue };
                if range.is_empty() {
                    continue;
                }
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.count, 0, range);
            }
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Rebuilds ground mesh `k` when its terrain or strip changed or the insect walked far
    /// from its centre.
    fn prepare_ground(&mut self, k: usize, terrain: &Terrain, focus_x: f32, y: (f32, f32)) {
        let stale = match &self.ground[k] {
            None => true,
            Some(g) => g.terrain != *terrain || g.y != y || (g.centre - focus_x).abs() > 50.0,
        };
        if stale {
            let centre = (focus_x / 10.0).round() * 10.0;
            self.ground[k] = Some(Ground {
                mesh: Mesh::new(
                    &self.device,
                    &self.queue,
                    &mesh::ground(terrain, centre, y),
                    "ground",
                ),
                centre,
                y,
                terrain: terrain.clone(),
            });
        }
    }

    fn depth_view(&mut self, width: u32, height: u32) -> wgpu::TextureView {
        match &self.depth {
            Some((view, w, h)) if *w == width && *h == height => view.clone(),
            _ => {
                let texture = image(
                    &self.device,
                    "depth",
                    (width, height),
                    DEPTH_FORMAT,
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                );
                let view = texture.create_view(&Default::default());
                self.depth = Some((view.clone(), width, height));
                view
            }
        }
    }
}

/// A 2D texture of one mip level and one sample.
fn image(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// An offscreen image: render into it, then copy its pixels to a buffer that can be mapped.
pub struct Offscreen {
    pub width: u32,
    pub height: u32,
    texture: wgpu::Texture,
    buffer: wgpu::Buffer,
    padded_row: u32,
}

/// The texture format of offscreen images.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Offscreen {
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Offscreen {
        let texture = image(
            device,
            "offscreen",
            (width, height),
            OFFSCREEN_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = (width * 4).div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded_row * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Offscreen {
            width,
            height,
            texture,
            buffer,
            padded_row,
        }
    }

    /// Draws a frame and starts copying it out; then map the buffer with [`Self::map`].
    pub fn render(&self, renderer: &mut Renderer, scene: &Scene, camera: &Camera) {
        let view = self.texture.create_view(&Default::default());
        renderer.render(&view, self.width, self.height, scene, camera);
        let mut encoder = renderer
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("copy"),
            });
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        renderer.queue.submit([encoder.finish()]);
    }

    /// Asks for the buffer to be mapped; `done` is called when it is (after the device has
    /// been polled: natively `PollType::wait_indefinitely()`, on WebGL `PollType::Poll` across
    /// event-loop turns).
    pub fn map(&self, done: impl FnOnce(bool) + wgpu::WasmNotSend + 'static) {
        self.buffer
            .map_async(wgpu::MapMode::Read, .., move |r| done(r.is_ok()));
    }

    /// The mapped pixels, RGBA rows top to bottom without padding; unmaps the buffer.
    pub fn pixels(&self) -> Option<Vec<u8>> {
        let data = self.buffer.get_mapped_range(..).ok()?;
        let mut out = Vec::with_capacity((self.width * self.height * 4) as usize);
        for row in data.chunks(self.padded_row as usize) {
            out.extend_from_slice(&row[..(self.width * 4) as usize]);
        }
        drop(data);
        self.buffer.unmap();
        Some(out)
    }
}
