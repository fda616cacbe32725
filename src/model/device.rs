//! Compute devices for the network: burn's `flex` on the CPU, `wgpu` on a GPU (Vulkan, Metal,
//! DX12). A wgpu runtime is initialised once per process and shared by every context that asks
//! for it (burn cannot re-initialise one), so the first answer — a device or the reason there is
//! none — is kept.

use std::sync::OnceLock;

use burn::prelude::*;
use burn::tensor::DeviceKind as WgpuKind;

use crate::config::DeviceKind;
use crate::error::{Error, Result};

static GPU: OnceLock<std::result::Result<Device, String>> = OnceLock::new();
static HARDWARE_GPU: OnceLock<Option<Device>> = OnceLock::new();

fn init(kind: WgpuKind) -> std::result::Result<Device, String> {
    let device = Device::wgpu_options().device_kind(kind).init().map_err(|e| e.to_string())?;
    // A first tiny round trip proves the adapter runs kernels (a broken driver fails here).
    let probe = std::panic::catch_unwind(|| Tensor::<1>::from_floats([1.0, 2.0], &device).sum().into_scalar::<f32>());
    match probe {
        Ok(v) if v == 3.0 => Ok(device),
        Ok(v) => Err(format!("the adapter computed 1 + 2 = {v}")),
        Err(_) => Err("the adapter failed its first kernel".into()),
    }
}

/// The device for `kind`:
/// - `Cpu`: flex.
/// - `Gpu`: wgpu's default adapter (a hardware GPU when there is one, else a software one such
///   as lavapipe); [`Error::DeviceUnavailable`] when there is none.
/// - `Auto`: a discrete or integrated GPU through wgpu when one exists, else flex (software
///   adapters are skipped: flex is faster than a software rasteriser).
pub fn device_for(kind: DeviceKind) -> Result<Device> {
    match kind {
        DeviceKind::Cpu => Ok(Device::flex()),
        DeviceKind::Gpu => GPU.get_or_init(|| init(WgpuKind::DefaultDevice)).clone().map_err(|e| Error::DeviceUnavailable(format!("device \"gpu\": no usable wgpu adapter ({e}); install a Vulkan driver (e.g. mesa-vulkan-drivers) or use \"cpu\""))),
        DeviceKind::Auto => Ok(HARDWARE_GPU.get_or_init(|| init(WgpuKind::DiscreteGpu(0)).or_else(|_| init(WgpuKind::IntegratedGpu(0))).ok()).clone().unwrap_or_else(Device::flex)),
    }
}
