//! wgpu on one canvas (WebGPU or WebGL2, whichever backend this bundle was built with): one
//! instance, surface, device and pipeline per widget (a WebGL2 context belongs to one canvas
//! anyway), 4× MSAA when the surface format allows it.

use crate::tess::{Mesh, Vertex};
use crate::web::now_ms;
use web_sys::HtmlCanvasElement;

/// WGSL for the WebGPU bundle (the browser compiles it).
#[cfg(not(feature = "webgl"))]
fn shader() -> wgpu::ShaderSource<'static> {
    wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into())
}

/// The same shader as naga IR for the WebGL2 bundle ([`crate::shader_ir`]): wgpu writes
/// GLSL from it without a WGSL parser in the bundle.
#[cfg(feature = "webgl")]
fn shader() -> wgpu::ShaderSource<'static> {
    wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(crate::shader_ir::module()))
}

pub struct Gpu {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    pipeline: wgpu::RenderPipeline,
    samples: u32,
    msaa: Option<wgpu::TextureView>,
    vbuf: Option<(wgpu::Buffer, u64)>,
    ibuf: Option<(wgpu::Buffer, u64)>,
    pub backend: String,
    /// Milliseconds from the start of the set-up to the adapter, the device, and the pipeline.
    pub setup_ms: [f64; 3],
    /// Milliseconds the last `draw` spent in the browser's GPU calls (acquiring the surface
    /// texture, submitting, presenting): the rasteriser's side, not the widget's work.
    pub browser_ms: f64,
}

impl Gpu {
    /// Starts setting up the GPU for `canvas`: the surface is made and the adapter requested
    /// before this returns, so the browser works on them while the widget loads its scene;
    /// the future finishes the set-up.
    pub fn start(canvas: HtmlCanvasElement) -> impl std::future::Future<Output = Result<Gpu, String>> {
        let w = canvas.width().max(1);
        let h = canvas.height().max(1);
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        // One backend per bundle (crates/rbkin-web-webgpu, crates/rbkin-web-webgl).
        desc.backends = if cfg!(feature = "webgpu") { wgpu::Backends::BROWSER_WEBGPU } else { wgpu::Backends::GL };
        let t0 = now_ms();
        let instance = wgpu::Instance::new(desc);
        let begun = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| format!("this browser offers neither WebGPU nor WebGL2 for the figure ({e})"))
            .map(|surface| {
                let adapter = instance.request_adapter(&wgpu::RequestAdapterOptions { compatible_surface: Some(&surface), ..Default::default() });
                (surface, adapter)
            });
        async move { Gpu::finish(instance, begun?, w, h, t0).await }
    }

    async fn finish(
        _instance: wgpu::Instance,
        (surface, adapter): (wgpu::Surface<'static>, impl std::future::Future<Output = Result<wgpu::Adapter, wgpu::RequestAdapterError>>),
        w: u32,
        h: u32,
        t0: f64,
    ) -> Result<Gpu, String> {
        let adapter = adapter.await.map_err(|e| format!("no graphics adapter (neither WebGPU nor WebGL2): {e}"))?;
        let t_adapter = now_ms() - t0;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("rbkin"),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no graphics device: {e}"))?;
        let t_device = now_ms() - t0;
        let mut config = surface.get_default_config(&adapter, w, h).ok_or("the canvas cannot be drawn on by this adapter")?;
        let caps = surface.get_capabilities(&adapter);
        // Prefer a non-sRGB format (colours are given in sRGB; tess converts for sRGB targets).
        if let Some(f) = caps.formats.iter().find(|f| !f.is_srgb()) {
            config.format = *f;
        }
        config.alpha_mode = caps.alpha_modes.first().copied().unwrap_or(config.alpha_mode);
        surface.configure(&device, &config);
        let samples = if adapter.get_texture_format_features(config.format).flags.sample_count_supported(4) { 4 } else { 1 };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("rbkin"), source: shader() });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: None, bind_group_layouts: &[], immediate_size: 0 });
        let attrs = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("rbkin"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attrs,
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: config.format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let backend = format!("{:?}", adapter.get_info().backend);
        let setup_ms = [t_adapter, t_device, now_ms() - t0];
        let mut g = Gpu { surface, device, queue, config, pipeline, samples, msaa: None, vbuf: None, ibuf: None, backend, setup_ms, browser_ms: 0.0 };
        g.make_msaa();
        Ok(g)
    }

    /// True when colours must be linear (the target encodes to sRGB).
    pub fn linear(&self) -> bool {
        self.config.format.is_srgb()
    }

    pub fn samples(&self) -> u32 {
        self.samples
    }

    fn make_msaa(&mut self) {
        self.msaa = (self.samples > 1).then(|| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("msaa"),
                    size: wgpu::Extent3d { width: self.config.width, height: self.config.height, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.config.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
    }

    pub fn resize(&mut self, w: u32, h: u32) {
        let (w, h) = (w.clamp(1, 8192), h.clamp(1, 8192));
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            self.surface.configure(&self.device, &self.config);
            self.make_msaa();
        }
    }

    fn upload(&mut self, data: &[u8], usage: wgpu::BufferUsages, index: bool) {
        let len = (data.len() as u64).max(4).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let slot = if index { &mut self.ibuf } else { &mut self.vbuf };
        if slot.as_ref().is_none_or(|(_, cap)| *cap < len) {
            let cap = len.next_power_of_two();
            let buf = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: cap,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            *slot = Some((buf, cap));
        }
        if let Some((buf, _)) = slot.as_ref() {
            let mut padded = data.to_vec();
            padded.resize(len as usize, 0);
            self.queue.write_buffer(buf, 0, &padded);
        }
    }

    pub fn draw(&mut self, mesh: &Mesh, background: [f32; 4]) -> Result<(), String> {
        let t0 = crate::web::now_ms();
        let acquired = self.surface.get_current_texture();
        self.browser_ms = crate::web::now_ms() - t0;
        let frame = match acquired {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                return Ok(());
            }
            other => return Err(format!("no surface texture: {other:?}")),
        };
        let view = frame.texture.create_view(&Default::default());
        let verts: Vec<u8> = mesh.vertices.iter().flat_map(|v| v.pos.iter().chain(&v.color).flat_map(|x| x.to_le_bytes())).collect();
        let idx: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        self.upload(&verts, wgpu::BufferUsages::VERTEX, false);
        self.upload(&idx, wgpu::BufferUsages::INDEX, true);
        let bg = background;
        let lin = |c: f32| {
            if self.linear() {
                if c <= 0.04045 {
                    c / 12.92
                } else {
                    ((c + 0.055) / 1.055).powf(2.4)
                }
            } else {
                c
            }
        };
        let clear = wgpu::Color { r: lin(bg[0]) as f64, g: lin(bg[1]) as f64, b: lin(bg[2]) as f64, a: bg[3] as f64 };
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let (target, resolve) = match &self.msaa {
                Some(m) => (m, Some(&view)),
                None => (&view, None),
            };
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("figure"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if !mesh.indices.is_empty() {
                if let (Some((vb, _)), Some((ib, _))) = (&self.vbuf, &self.ibuf) {
                    pass.set_pipeline(&self.pipeline);
                    pass.set_vertex_buffer(0, vb.slice(..));
                    pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..mesh.indices.len() as u32, 0, 0..1);
                }
            }
        }
        let cmd = enc.finish();
        let t1 = crate::web::now_ms();
        self.queue.submit([cmd]);
        self.queue.present(frame);
        self.browser_ms += crate::web::now_ms() - t1;
        Ok(())
    }
}
