//! The wgpu backend's device: headless (no surface), requested within the adapter's own limits,
//! with error handling that never panics.
//!
//! wgpu's default uncaptured-error handler panics. `GpuContext` installs its own, which records
//! the error; passes wrap their work in error scopes and turn what they catch into `GpuError`s
//! naming the pass. A lost device (driver reset, `Device::destroy`, out of memory) is recorded by
//! the device-lost callback and read by the frame loop, which moves the run to the CPU from the
//! next frame (`Engine::run_frame`).
//!
//! **GL from several threads.** wgpu's GL backend serialises every call on an adapter through
//! one context lock, which it waits for at most 6 s and then panics ("Could not lock adapter
//! context"); llvmpipe holds it longer than that while compiling a large pipeline or running a
//! long dispatch. So GL work on one device is serialised by our own lock first, which waits as
//! long as it takes: `GpuContext::exclusive`, held by `Engine::run_frame` for the whole frame
//! and by `Engine`'s drop (dropping a wgpu object is a GL call too). A lock rather than one
//! thread owning the GL device because the passes call wgpu directly, and GL gives no
//! parallelism to lose (wgpu-hal serialises it anyway); on Vulkan, Metal and DX12, which are
//! thread-safe, the lock is not taken.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use parking_lot::{ReentrantMutex, ReentrantMutexGuard};
use wgpu::{Adapter, Device, Queue};

/// What an adapter is, as `candela info` lists it and reports record it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct AdapterSummary {
    pub name: String,
    /// "vulkan", "gl", "metal", "dx12".
    pub api: String,
    /// "discrete", "integrated", "virtual", "cpu", "other".
    pub device_type: String,
    pub driver: String,
}

impl AdapterSummary {
    pub fn of(adapter: &Adapter) -> AdapterSummary {
        let info = adapter.get_info();
        let device_type = match info.device_type {
            wgpu::DeviceType::DiscreteGpu => "discrete",
            wgpu::DeviceType::IntegratedGpu => "integrated",
            wgpu::DeviceType::VirtualGpu => "virtual",
            wgpu::DeviceType::Cpu => "cpu",
            wgpu::DeviceType::Other => "other",
        };
        let driver = [info.driver.as_str(), info.driver_info.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" ");
        AdapterSummary {
            name: info.name.clone(),
            api: info.backend.to_str().to_string(),
            device_type: device_type.into(),
            driver,
        }
    }

    /// A GPU in hardware, not a software rasterizer. Mesa's llvmpipe (GL) reports itself as
    /// "other" rather than "cpu", so the names of the known software drivers count too.
    pub fn is_hardware(&self) -> bool {
        let software = ["llvmpipe", "lavapipe", "softpipe", "swiftshader", "warp"];
        let name = self.name.to_lowercase();
        self.device_type != "cpu" && !software.iter().any(|s| name.contains(s))
    }
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, {}", self.name, self.api, self.device_type)?;
        if !self.driver.is_empty() {
            write!(f, ", {}", self.driver)?;
        }
        f.write_str(")")
    }
}

/// Why the GPU could not do what was asked.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter was found (wgpu found none on Vulkan, GL, Metal or DX12)")]
    NoAdapter,
    #[error("the adapter {adapter} refused a device: {message}")]
    RequestDevice { adapter: String, message: String },
    #[error("the {pass} pass's GPU work failed validation: {message}")]
    Validation { pass: String, message: String },
    #[error("the {pass} pass ran out of GPU memory: {message}")]
    OutOfMemory { pass: String, message: String },
    #[error("the GPU device was lost: {0}")]
    Lost(String),
    #[error("the adapter {adapter} cannot {what}")]
    Unsupported { adapter: String, what: String },
}

impl GpuError {
    /// Whether the device is gone (lost, or out of memory): later frames must run on the CPU.
    pub fn loses_device(&self) -> bool {
        matches!(self, GpuError::Lost(_) | GpuError::OutOfMemory { .. })
    }
}

/// Every adapter wgpu finds on this machine, on every API it was built with, in a fixed order
/// (by API, then name) so tests and `info` list them the same way each run.
pub fn adapters() -> Vec<Adapter> {
    let instance = instance();
    let mut found = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    found.sort_by_key(|a| {
        let info = a.get_info();
        (info.backend.to_str(), info.name.clone())
    });
    found
}

/// The adapters in order of preference: hardware before software, then native APIs before GL
/// (wgpu's GL backend remaps clip depth to [−1, 1], which costs reversed Z its precision, and
/// llvmpipe's GL renders into no 32-bit float target).
fn preferred() -> Vec<Adapter> {
    let mut all = adapters();
    all.sort_by_key(|a| {
        let summary = AdapterSummary::of(a);
        (!summary.is_hardware(), summary.api == "gl")
    });
    all
}

fn instance() -> wgpu::Instance {
    // Environment variables (WGPU_BACKEND, …) still narrow the choice, as wgpu documents.
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

/// A device on one adapter, and what went wrong on it.
pub struct GpuContext {
    pub adapter: Adapter,
    pub device: Device,
    pub queue: Queue,
    pub summary: AdapterSummary,
    /// Set by the device-lost callback (or by a pass that met out-of-memory): why the device is
    /// unusable.
    lost: Arc<Mutex<Option<String>>>,
    /// Errors no error scope caught, in order.
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Per-device state that passes share between engines on this device (pipelines: llvmpipe
    /// compiles each for seconds), one value per type.
    shared: Mutex<HashMap<TypeId, Arc<dyn Any + Send + Sync>>>,
    /// Chosen by `--backend auto`: what the adapter lacks (an MSAA count) is replaced by the
    /// nearest it has, and reported, instead of failing.
    pub adapts: bool,
    /// On GL only: serialises this device's users (see the module's doc). Reentrant, so a
    /// holder may call code that takes it again.
    gl_lock: Option<ReentrantMutex<()>>,
}

/// Exclusive use of a GL device by this thread, until dropped (nothing on other APIs).
#[derive(Debug)]
#[must_use = "the device is exclusive only while this is held"]
pub struct GpuExclusive<'a> {
    _held: Option<ReentrantMutexGuard<'a, ()>>,
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext").field("adapter", &self.summary).finish_non_exhaustive()
    }
}

impl GpuContext {
    /// A device on `adapter`, with the adapter's full limits and the features the passes use
    /// where the adapter has them.
    pub fn new(adapter: Adapter) -> Result<GpuContext, GpuError> {
        let limits = adapter.limits();
        GpuContext::with_limits(adapter, limits)
    }

    /// A device on `adapter` with `limits` (at most the adapter's): a smaller device, as tests of
    /// the limit checks make one.
    pub fn with_limits(adapter: Adapter, limits: wgpu::Limits) -> Result<GpuContext, GpuError> {
        let summary = AdapterSummary::of(&adapter);
        let gl_lock = (adapter.get_info().backend == wgpu::Backend::Gl).then(|| ReentrantMutex::new(()));
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("candela"),
            required_features: adapter.features() & optional_features(),
            required_limits: limits,
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
            .map_err(|e| GpuError::RequestDevice { adapter: summary.to_string(), message: e.to_string() })?;
        let lost = Arc::new(Mutex::new(None));
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let on_lost = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            let mut lost = on_lost.lock().unwrap_or_else(|p| p.into_inner());
            lost.get_or_insert_with(|| format!("{reason:?}: {message}"));
        });
        let on_error = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            on_error.lock().unwrap_or_else(|p| p.into_inner()).push(error.to_string());
        }));
        Ok(GpuContext {
            adapter,
            device,
            queue,
            summary,
            lost,
            uncaptured,
            shared: Mutex::new(HashMap::new()),
            adapts: false,
            gl_lock,
        })
    }

    /// Waits until no other thread uses this device, and keeps it so until the result is
    /// dropped: on GL, whose driver lock panics after 6 s (see the module's doc). Hold it
    /// around GPU work done outside `Engine::run_frame` on a device that other threads share
    /// (the tests' devices). Take it on the thread that drives the work, never inside a pass:
    /// the frame already holds it.
    pub fn exclusive(&self) -> GpuExclusive<'_> {
        GpuExclusive { _held: self.gl_lock.as_ref().map(|l| l.lock()) }
    }

    /// The preferred hardware GPU, if any.
    pub fn hardware() -> Option<Result<GpuContext, GpuError>> {
        preferred().into_iter().find(|a| AdapterSummary::of(a).is_hardware()).map(GpuContext::new)
    }

    /// The preferred adapter of any kind.
    pub fn any() -> Result<GpuContext, GpuError> {
        preferred().into_iter().next().map_or(Err(GpuError::NoAdapter), GpuContext::new)
    }

    /// This device's one `T`, made by `make` on first use (a failed `make` is tried again next
    /// time).
    pub fn shared<T: Send + Sync + 'static>(
        &self,
        make: impl FnOnce() -> Result<T, GpuError>,
    ) -> Result<Arc<T>, GpuError> {
        let mut shared = self.shared.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(value) = shared.get(&TypeId::of::<T>()) {
            return Ok(value.clone().downcast::<T>().expect("keyed by its type"));
        }
        let value = Arc::new(make()?);
        shared.insert(TypeId::of::<T>(), value.clone());
        Ok(value)
    }

    /// Why the device is unusable, if it is.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// Marks the device unusable (out of memory mid-frame): later frames go to the CPU.
    pub fn mark_lost(&self, why: &str) {
        self.lost.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert_with(|| why.to_string());
    }

    /// Errors that reached the uncaptured handler since the last call.
    pub fn take_uncaptured(&self) -> Vec<String> {
        std::mem::take(&mut *self.uncaptured.lock().unwrap_or_else(|p| p.into_inner()))
    }

    /// Runs `f` inside validation and out-of-memory error scopes and reports what they caught,
    /// naming `pass`.
    pub fn scoped<R>(&self, pass: &str, f: impl FnOnce() -> R) -> Result<R, GpuError> {
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = f();
        let validation = pollster::block_on(validation.pop());
        let memory = pollster::block_on(memory.pop());
        if let Some(e) = memory {
            self.mark_lost(&format!("out of memory in the {pass} pass"));
            return Err(GpuError::OutOfMemory { pass: pass.into(), message: e.to_string() });
        }
        if let Some(e) = validation {
            // A destroyed or lost device shows first as invalid objects; polling lets the
            // device-lost callback run, so the error says what really happened.
            if let Err(poll) = self.device.poll(wgpu::PollType::Poll) {
                self.mark_lost(&poll.to_string());
            }
            if let Some(why) = self.lost() {
                return Err(GpuError::Lost(why));
            }
            return Err(GpuError::Validation { pass: pass.into(), message: e.to_string() });
        }
        if let Some(why) = self.lost() {
            return Err(GpuError::Lost(why));
        }
        // Errors no scope caught (raised on another thread, whose scope stack is its own) are
        // this pass's too: the device's other users report theirs inside their own scopes.
        let stray = self.take_uncaptured();
        if !stray.is_empty() {
            let message = format!("(outside the error scopes) {}", stray.join("\n"));
            return Err(GpuError::Validation { pass: pass.into(), message });
        }
        Ok(result)
    }

    /// Checks a buffer of `bytes` against the device's limits before it is allocated; the error
    /// names `what` it was for.
    pub fn check_buffer(&self, what: &str, bytes: u64) -> Result<(), GpuError> {
        let limits = self.device.limits();
        let max = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        if bytes > max {
            return Err(GpuError::Unsupported {
                adapter: self.summary.to_string(),
                what: format!("hold {what} ({bytes} bytes; its largest storage buffer is {max} bytes)"),
            });
        }
        Ok(())
    }

    /// Checks a texture of `width`×`height` against the device's limits before it is
    /// allocated; the error names `what` it was for.
    pub fn check_texture(&self, what: &str, width: u32, height: u32) -> Result<(), GpuError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(GpuError::Unsupported {
                adapter: self.summary.to_string(),
                what: format!("hold {what} of {width}×{height} (its largest texture side is {max})"),
            });
        }
        Ok(())
    }

    /// A buffer holding `bytes`, written through the queue. (wgpu's `create_buffer_init` maps
    /// the buffer at creation and panics when the device is gone; this records the error
    /// instead, for the pass's error scope.)
    pub fn buffer_with(&self, label: &str, usage: wgpu::BufferUsages, bytes: &[u8]) -> wgpu::Buffer {
        let size = (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut padded;
        let data = if size as usize == bytes.len() {
            bytes
        } else {
            padded = bytes.to_vec();
            padded.resize(size as usize, 0);
            &padded
        };
        self.queue.write_buffer(&buffer, 0, data);
        buffer
    }

    /// A bind group of one dynamic-offset uniform binding: `size` bytes of `buffer` at each
    /// offset a draw picks (per-draw transforms).
    pub fn dynamic_uniform_group(
        &self,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        buffer: &wgpu::Buffer,
        size: u64,
    ) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size),
                }),
            }],
        })
    }

    /// A 2D render target of `width`×`height`.
    pub fn render_target(
        &self,
        label: &str,
        (width, height): (u32, u32),
        format: wgpu::TextureFormat,
        samples: u32,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: usage | wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
    }

    /// Maps a submitted `MAP_READ` buffer for reading and waits until it is: the bytes are then
    /// `buffer.slice(..).get_mapped_range()` (unmap after).
    pub fn map_for_reading(&self, buffer: &wgpu::Buffer) -> Result<wgpu::BufferView, GpuError> {
        let slice = buffer.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        self.wait()?;
        let failed = |why: String| GpuError::Lost(format!("reading a buffer back: {why}"));
        match receiver.recv() {
            Ok(Ok(())) => slice.get_mapped_range().map_err(|e| failed(e.to_string())),
            Ok(Err(e)) => Err(failed(e.to_string())),
            Err(_) => Err(failed("the map never completed".into())),
        }
    }

    /// Maps a submitted `MAP_READ` buffer, waits for it and returns its little-endian u32s.
    pub fn read_buffer(&self, buffer: &wgpu::Buffer) -> Result<Vec<u32>, GpuError> {
        let mapped = self.map_for_reading(buffer)?;
        let words = mapped.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        drop(mapped);
        buffer.unmap();
        Ok(words)
    }

    /// The words of `buffer` (made with `COPY_SRC`), copied to a staging buffer and read back.
    pub fn copy_and_read(&self, buffer: &wgpu::Buffer) -> Result<Vec<u32>, GpuError> {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: buffer.size(),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, buffer.size());
        self.queue.submit([encoder.finish()]);
        self.read_buffer(&staging)
    }

    /// A storage buffer holding `bytes`, at least `element` long: a runtime-sized array binding
    /// holds at least one element, so an empty table binds one of zeros.
    pub fn storage_with(&self, label: &str, bytes: &[u8], element: usize) -> wgpu::Buffer {
        if bytes.len() >= element {
            return self.buffer_with(label, wgpu::BufferUsages::STORAGE, bytes);
        }
        let mut padded = bytes.to_vec();
        padded.resize(element, 0);
        self.buffer_with(label, wgpu::BufferUsages::STORAGE, &padded)
    }

    /// A bind group whose binding i is all of `buffers[i]`.
    pub fn bind_buffers(
        &self,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
    }

    /// Waits until the queue has finished everything submitted.
    pub fn wait(&self) -> Result<(), GpuError> {
        self.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Lost(e.to_string()))?;
        match self.lost() {
            Some(why) => Err(GpuError::Lost(why)),
            None => Ok(()),
        }
    }

    /// The MSAA sample counts `format` supports as a render target here.
    pub fn sample_counts(&self, format: wgpu::TextureFormat) -> Vec<u32> {
        let flags = self.adapter.get_texture_format_features(format).flags;
        [1, 2, 4, 8, 16].into_iter().filter(|&n| n == 1 || flags.sample_count_supported(n)).collect()
    }
}

/// A pass's GPU state for one device (pipelines, uploaded meshes), kept in the pass system's
/// `Local` between frames and made again when the backend's device changes.
#[derive(Debug)]
pub struct DeviceState<T> {
    gpu: Arc<GpuContext>,
    state: T,
}

impl<T> DeviceState<T> {
    /// The state in `slot` for `gpu`, made by `make` if the slot is empty or holds another
    /// device's.
    pub fn for_device<'a>(
        slot: &'a mut Option<DeviceState<T>>,
        gpu: &Arc<GpuContext>,
        make: impl FnOnce(Arc<GpuContext>) -> Result<T, GpuError>,
    ) -> Result<&'a mut T, GpuError> {
        if !slot.as_ref().is_some_and(|s| Arc::ptr_eq(&s.gpu, gpu)) {
            *slot = Some(DeviceState { gpu: gpu.clone(), state: make(gpu.clone())? });
        }
        Ok(&mut slot.as_mut().expect("just made").state)
    }
}

/// A bind-group-layout entry for a buffer at `binding`, seen by `visibility`; `dynamic` for
/// per-draw offsets into one uniform buffer.
pub fn buffer_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BufferBindingType,
    dynamic: bool,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: dynamic, min_binding_size: None },
        count: None,
    }
}

/// Features used where present; none is required.
fn optional_features() -> wgpu::Features {
    wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn software_drivers_are_not_hardware() {
        let summary = |name: &str, device_type: &str| AdapterSummary {
            name: name.into(),
            api: "gl".into(),
            device_type: device_type.into(),
            driver: String::new(),
        };
        assert!(!summary("llvmpipe (LLVM 15.0.6, 256 bits)", "other").is_hardware());
        assert!(!summary("anything", "cpu").is_hardware());
        assert!(summary("NVIDIA H100", "discrete").is_hardware());
    }

    #[test]
    fn every_adapter_found_gives_a_device() {
        for adapter in adapters() {
            let summary = AdapterSummary::of(&adapter);
            println!("adapter: {summary}");
            let gpu = GpuContext::new(adapter).unwrap_or_else(|e| panic!("{summary}: {e}"));
            println!("  rgba16float MSAA: {:?}", gpu.sample_counts(wgpu::TextureFormat::Rgba16Float));
            assert!(gpu.lost().is_none());
        }
    }
}
