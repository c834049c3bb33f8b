//! The 3D view: a wgpu surface on the page's canvas (WebGPU where the browser has it, WebGL2
//! otherwise, WebGL2 always with `?renderer=webgl`), and the camera the user drives.

use carausius_render::{Camera, Renderer, Scene};
use carausius_session::page::gesture::CameraMove;
use web_sys::HtmlCanvasElement;

/// The canvas, its surface and the renderer.
pub struct View3d {
    /// Kept alive for as long as its surface: on WebGPU the surface needs it.
    _instance: wgpu::Instance,
    _adapter: wgpu::Adapter,
    pub canvas: HtmlCanvasElement,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    pub renderer: Renderer,
    pub backend: String,
    pub camera: Camera,
    /// The camera has framed the insect (done once, on the first frame).
    framed: bool,
    /// What the canvas shows: the scene, camera and buffer size of the last frame drawn. A
    /// frame that would draw the same is skipped, so a paused page with a still camera leaves
    /// the GPU (and, with software rendering, the CPU) idle.
    shown: Option<(Scene, Camera, (u32, u32))>,
    /// Frames drawn since the view was made.
    pub frames_drawn: u64,
}

impl View3d {
    /// Sets up the renderer on `canvas`. `force_webgl` skips WebGPU.
    pub async fn new(canvas: HtmlCanvasElement, force_webgl: bool) -> Result<View3d, String> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = if force_webgl {
            wgpu::Backends::GL
        } else {
            wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL
        };
        let instance = if force_webgl {
            wgpu::Instance::new(desc)
        } else {
            wgpu::util::new_instance_with_webgpu_detection(desc).await
        };
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| format!("no drawing surface: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::LowPower,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| format!("neither WebGPU nor WebGL2 is available: {e}"))?;
        let info = adapter.get_info();
        let backend = match info.backend {
            wgpu::Backend::BrowserWebGpu => "WebGPU".to_string(),
            wgpu::Backend::Gl => "WebGL2".to_string(),
            _ => "native".to_string(),
        };
        let (device, queue) = carausius_render::device_for(&adapter).await?;
        device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
            web_sys::console::error_1(&format!("carausius 3D view: {e}").into());
        }));
        let (w, h) = (canvas.width().max(1), canvas.height().max(1));
        let mut config = surface
            .get_default_config(&adapter, w, h)
            .ok_or("the canvas cannot be drawn on")?;
        // Plain (non-sRGB) formats where offered, so colours match the offscreen images.
        let caps = surface.get_capabilities(&adapter);
        if config.format.is_srgb()
            && let Some(f) = caps.formats.iter().find(|f| !f.is_srgb())
        {
            config.format = *f;
        }
        config.usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        surface.configure(&device, &config);
        let renderer = Renderer::new(device, queue, config.format);
        Ok(View3d {
            _instance: instance,
            _adapter: adapter,
            canvas,
            surface,
            config,
            renderer,
            backend,
            camera: Camera::default(),
            framed: false,
            shown: None,
            frames_drawn: 0,
        })
    }

    /// Moves the camera as a gesture or key asked.
    pub fn turn(&mut self, m: CameraMove) {
        let h = self.css_size().y;
        match m {
            CameraMove::Orbit(dx, dy) => self.camera.orbit(dx, dy),
            CameraMove::Pan(dx, dy) => self.camera.pan(dx, dy, h),
            CameraMove::Zoom(f) => self.camera.zoom(f),
        }
    }

    /// Frames the insect again on the next frame (after a change of view).
    pub fn reframe(&mut self) {
        self.framed = false;
    }

    /// Matches the drawing buffer to the canvas's displayed size; a new shape is framed again.
    fn fit(&mut self) {
        let ratio = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .min(2.0);
        let w = ((self.canvas.client_width() as f64 * ratio) as u32).clamp(1, 2048);
        let h = ((self.canvas.client_height() as f64 * ratio) as u32).clamp(1, 2048);
        if w != self.config.width || h != self.config.height {
            let aspect = |w: u32, h: u32| w as f32 / h.max(1) as f32;
            if (aspect(w, h) / aspect(self.config.width, self.config.height) - 1.0).abs() > 0.02 {
                self.framed = false;
            }
            self.canvas.set_width(w);
            self.canvas.set_height(h);
            self.config.width = w;
            self.config.height = h;
            self.surface.configure(&self.renderer.device, &self.config);
        }
    }

    /// Draws one frame of `scene`, and keeps it as what the canvas shows.
    pub fn draw(&mut self, scene: Scene) {
        self.fit();
        self.camera.track(scene.focus);
        if !self.framed {
            let aspect = self.config.width as f32 / self.config.height.max(1) as f32;
            if self.frames_drawn == 0 && self.camera.view == carausius_render::View::Orbit {
                self.camera = self.camera.first_orbit(aspect);
            }
            self.camera
                .frame(&scene.outline, aspect, carausius_render::FIRST_VIEW_FILL);
            self.framed = true;
        }
        let size = (self.config.width, self.config.height);
        if let Some((scene_shown, camera_shown, size_shown)) = &self.shown
            && *scene_shown == scene
            && *camera_shown == self.camera
            && *size_shown == size
        {
            return;
        }
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            other => {
                web_sys::console::warn_1(
                    &format!("carausius 3D view: no frame ({other:?})").into(),
                );
                self.surface.configure(&self.renderer.device, &self.config);
                self.shown = None;
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        self.renderer
            .render(&view, size.0, size.1, &scene, &self.camera);
        self.renderer.queue.present(frame);
        self.shown = Some((scene, self.camera, size));
        self.frames_drawn += 1;
    }

    /// Size of the drawing buffer in CSS pixels' terms: (width, height) of what the user sees.
    pub fn css_size(&self) -> glam::Vec2 {
        glam::Vec2::new(
            self.canvas.client_width() as f32,
            self.canvas.client_height() as f32,
        )
    }
}
