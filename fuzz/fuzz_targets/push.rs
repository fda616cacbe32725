//! The C ABI's push entry points, driven by a little program read from the fuzz input.
//!
//! Input: one config selector byte (a curated config, the compact preset through NULL or "", or
//! a JSON config taken from the input), then up to `MAX_OPS` operations on one context created
//! without weights: push_pose, push_lidar, push_radar (arbitrary timestamps, poses, extrinsics,
//! layouts — strides, scalar types, offsets — counts, flags, sensor ids and point values),
//! set_map (arbitrary sizes, dtypes, layouts, `data_bytes`, resolutions, poses), compute_inputs
//! (+ get_info and every get_tensor, with the documented invariants checked), run (no model),
//! get_config, last_error, destroy + use of the dead handle + re-create, and NULL arguments.
//!
//! The harness never lies about its own memory: every points / pixel buffer is exactly as long
//! as the struct claims by the header's rule (`(n − 1)·stride + end of the last field`, or
//! `data_bytes`), and ends at a PROT_NONE page, so the library reading one byte more faults.
//! A claim above `MAX_BUF` is not made (the op is skipped). `LIRANET_STATUS_INTERNAL` (a panic
//! caught at the boundary) and any broken invariant is a crash; every other status is fine.

#![no_main]

use std::ffi::{CString, c_char, c_void};
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use liranet::Config;
use liranet::ffi::context::*;
use liranet::ffi::inputs::*;
use liranet::ffi::push::*;
use liranet::ffi::run::*;
use liranet::ffi::status::liranet_status::{self, *};
use liranet_fuzz::{Bytes, GuardedBuf, check, install_log_sink};

/// Largest points / pixel buffer the harness hands over, bytes.
const MAX_BUF: usize = 1 << 20;
/// Operations per input.
const MAX_OPS: usize = 48;
/// A config taken from the input is used only when its occupancy volume L·Z·H·W (and its radar
/// grid) stays under this many cells: bigger grids are legitimate but make one execution take
/// seconds and gigabytes (the `config` target covers such configs at creation).
const MAX_CELLS: usize = 2_000_000;

struct Preset {
    json: Option<CString>,
    cfg: Config,
}

fn edit(f: impl FnOnce(&mut serde_json::Value)) -> Preset {
    let mut v: serde_json::Value = serde_json::from_str(&Config::compact().to_json()).unwrap();
    // A small grid keeps compute_inputs cheap: 16 m × 16 m at 0.4 m (40 × 40 cells).
    v["lidar"]["x_min"] = (-8.0).into();
    v["lidar"]["x_max"] = 8.0.into();
    v["lidar"]["y_min"] = (-8.0).into();
    v["lidar"]["y_max"] = 8.0.into();
    f(&mut v);
    let s = v.to_string();
    let cfg = Config::from_json(&s).unwrap_or_else(|e| panic!("curated config does not validate: {e}\n{s}"));
    Preset { json: Some(CString::new(s).unwrap()), cfg }
}

fn presets() -> &'static [Preset] {
    static P: OnceLock<Vec<Preset>> = OnceLock::new();
    P.get_or_init(|| {
        install_log_sink();
        vec![
            edit(|_| {}),
            edit(|v| {
                v["lidar"]["skip_non_finite"] = true.into();
                v["radar"]["neighbors"] = 3.into();
                v["radar"]["max_distance_cells"] = serde_json::Value::Null;
            }),
            edit(|v| {
                v["radar"]["enabled"] = false.into();
                v["lidar"]["sweeps"] = 1.into();
                v["lidar"]["max_points_per_sweep"] = 16.into();
                v["radar"]["max_points_per_frame"] = 8.into();
                v["radar"]["max_points_per_sweep"] = 16.into();
                v["map"]["max_pixels"] = 64.into();
                v["buffer"]["max_poses"] = 4.into();
                v["buffer"]["max_pose_extrapolation_s"] = 0.0.into();
            }),
            edit(|v| {
                v["radar"]["grid_ratio"] = 1.0.into();
                v["radar"]["sweeps"] = 8.into();
                v["radar"]["history_s"] = 2.0.into();
                v["radar"]["stale_after_s"] = 0.01.into();
                v["lidar"]["sweeps"] = 8.into();
                v["lidar"]["sweep_interval_s"] = 0.05.into();
                v["lidar"]["skip_non_finite"] = true.into();
                v["buffer"]["pose_history_s"] = 10.0.into();
                v["buffer"]["max_pose_extrapolation_s"] = 1.0.into();
                v["map"]["channels"] = 1.into();
            }),
            edit(|v| {
                v["lidar"]["x_min"] = (-3.3).into();
                v["lidar"]["x_max"] = 9.1.into();
                v["lidar"]["y_min"] = (-5.0).into();
                v["lidar"]["y_max"] = 5.0.into();
                v["lidar"]["resolution_m"] = 0.7.into();
                v["lidar"]["z_min"] = (-0.5).into();
                v["lidar"]["z_max"] = 1.0.into();
                v["lidar"]["z_resolution_m"] = 0.3.into();
                v["radar"]["grid_ratio"] = 0.3.into();
                v["buffer"]["velocity_window_s"] = 0.2.into();
            }),
            // The compact preset itself (200 × 200 cells), by "" and by NULL.
            Preset { json: Some(CString::new("").unwrap()), cfg: Config::compact() },
            Preset { json: None, cfg: Config::compact() },
        ]
    })
}

struct State {
    ctx: *mut liranet_context,
    clock: i64,
    cfg: Config,
    json: Option<CString>,
}

impl State {
    fn create(json: Option<CString>, cfg: Config) -> Option<State> {
        let mut ctx: *mut liranet_context = std::ptr::dangling_mut();
        let s = check("liranet_context_create", liranet_context_create(json.as_ref().map_or(std::ptr::null(), |c| c.as_ptr()), std::ptr::null(), &mut ctx));
        if s != LIRANET_STATUS_OK {
            assert!(ctx.is_null(), "a failed liranet_context_create must set *out_ctx to NULL");
            return None;
        }
        assert!(!ctx.is_null());
        Some(State { ctx, clock: 0, cfg, json })
    }
}

fn timestamp(b: &mut Bytes, st: &State) -> i64 {
    let c = st.clock;
    match b.u8() % 10 {
        0 | 1 => c,
        2 => c.wrapping_add(b.u16() as i64 * 10),
        3 => c.wrapping_sub(b.u16() as i64 * 10),
        4 => c.wrapping_add(b.u8() as i64 * 10_000),
        5 => c.wrapping_add(b.u16() as i64 * 1000),
        6 => c.wrapping_add(b.i32() as i64),
        7 => b.i64(),
        8 => {
            let edge = [LIRANET_MAX_ABS_TIMESTAMP_US, -LIRANET_MAX_ABS_TIMESTAMP_US, i64::MAX, i64::MIN, 0][b.u8() as usize % 5];
            edge.wrapping_add(b.i8_small())
        }
        _ => c.wrapping_add(100_000),
    }
}

trait Small {
    fn i8_small(&mut self) -> i64;
}
impl Small for Bytes<'_> {
    fn i8_small(&mut self) -> i64 {
        self.u8() as i8 as i64
    }
}

/// Column-major rigid transform from roll, pitch, yaw and a translation.
fn rigid(roll: f64, pitch: f64, yaw: f64, t: [f64; 3]) -> [f64; 16] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    // R = Rz(yaw) · Ry(pitch) · Rx(roll), row-major r[i][j].
    let r = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ];
    let mut m = [0.0; 16];
    for j in 0..3 {
        for i in 0..3 {
            m[j * 4 + i] = r[i][j];
        }
    }
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m[15] = 1.0;
    m
}

fn angle(b: &mut Bytes) -> f64 {
    b.u16() as f64 / 65536.0 * std::f64::consts::TAU
}

/// A pose or extrinsic: mostly rigid (planar or full 3-D), sometimes raw or one entry corrupted.
fn pose(b: &mut Bytes, scale: f64) -> [f64; 16] {
    match b.u8() % 8 {
        0..=3 => rigid(0.0, 0.0, angle(b), [b.i16() as f64 * scale, b.i16() as f64 * scale, b.i8_small() as f64 * 0.05]),
        4 => rigid(angle(b), angle(b), angle(b), [b.i16() as f64 * scale, b.i16() as f64 * scale, b.i16() as f64 * scale]),
        5 => {
            let mut m = [0.0; 16];
            for v in &mut m {
                *v = b.f64();
            }
            m
        }
        6 => {
            let mut m = rigid(0.0, 0.0, angle(b), [b.i16() as f64 * scale, 0.0, 0.0]);
            let k = b.u8() as usize % 16;
            m[k] = b.f64();
            m
        }
        _ => rigid(0.0, 0.0, 0.0, [0.0; 3]),
    }
}

/// A layout as raw (stride, scalar type, offsets); `fields` is 4 for lidar, 5 for radar.
fn layout(b: &mut Bytes, fields: usize) -> (u32, u32, [i32; 5]) {
    let f32p = |n: usize| -> [i32; 5] {
        let mut o = [-1; 5];
        for (k, v) in o.iter_mut().enumerate().take(n) {
            *v = 4 * k as i32;
        }
        o
    };
    match b.u8() % 9 {
        0 | 1 => (4 * fields as u32, LIRANET_SCALAR_F32, f32p(fields)),
        2 => (32, LIRANET_SCALAR_F32, [0, 4, 8, 16, if fields == 5 { 20 } else { -1 }]),
        3 => {
            let mut o = [-1; 5];
            for (k, v) in o.iter_mut().enumerate().take(fields) {
                *v = 8 * k as i32;
            }
            (8 * fields as u32, LIRANET_SCALAR_F64, o)
        }
        4 => {
            // Optional fields absent.
            if fields == 5 { (12, LIRANET_SCALAR_F32, [0, 4, -1, -1, 8]) } else { (12, LIRANET_SCALAR_F32, [0, 4, 8, -1, -1]) }
        }
        5 | 6 => {
            let stride = b.u8() as u32 % 80;
            let scalar = b.u8() as u32 % 3;
            let mut o = [-1; 5];
            for v in o.iter_mut().take(fields) {
                *v = (b.u8() as i8 as i32) % 64;
            }
            (stride, scalar, o)
        }
        7 => (b.u16() as u32, LIRANET_SCALAR_F32, f32p(fields)),
        _ => {
            let stride = b.u32();
            let scalar = b.u32();
            let mut o = [-1; 5];
            for v in o.iter_mut().take(fields) {
                *v = b.i32();
            }
            (stride, scalar, o)
        }
    }
}

fn scalar_size(t: u32) -> usize {
    if t == LIRANET_SCALAR_F32 { 4 } else { 8 }
}

/// The header's size rule for `n` records: `(n − 1)·stride + end of the last field` (offsets
/// other than ≥ 0 do not count), at least 1 byte; `None` above `MAX_BUF`.
fn claim(n: u64, stride: u32, scalar: u32, offsets: &[i32]) -> Option<usize> {
    if n == 0 {
        return Some(0);
    }
    let sz = scalar_size(scalar) as u128;
    let end = offsets.iter().filter(|o| **o >= 0).map(|o| *o as u128 + sz).max().unwrap_or(0).max(1);
    let need = (n as u128 - 1) * stride as u128 + end;
    (need <= MAX_BUF as u128).then_some(need as usize)
}

fn count(b: &mut Bytes) -> u64 {
    match b.u8() % 5 {
        0 | 1 => (b.u8() % 24) as u64,
        2 => (b.u16() % 2048) as u64,
        3 => b.u16() as u64,
        _ => b.u32() as u64,
    }
}

fn put(buf: &mut [u8], at: usize, scalar: u32, v: f64) {
    if scalar == LIRANET_SCALAR_F32 {
        if let Some(d) = buf.get_mut(at..at + 4) {
            d.copy_from_slice(&(v as f32).to_ne_bytes());
        }
    } else if let Some(d) = buf.get_mut(at..at + 8) {
        d.copy_from_slice(&v.to_ne_bytes());
    }
}

const SPECIAL: [f64; 8] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e30, -1e30, f64::MAX, 1e-40, 0.0];

/// Fills `n` records: templates repeated with a drift (values in the grid's range), raw bytes,
/// or templates with special values injected.
fn fill(b: &mut Bytes, buf: &mut [u8], n: usize, stride: u32, scalar: u32, offsets: &[i32]) {
    let mode = b.u8() % 4;
    if mode == 3 || scalar > 1 {
        let n = b.u8() as usize;
        let pat = b.take(n);
        if !pat.is_empty() {
            for (i, x) in buf.iter_mut().enumerate() {
                *x = pat[i % pat.len()];
            }
        }
        return;
    }
    let k = (b.u8() % 8) as usize + 1;
    let scales = [0.25, 0.25, 0.05, 1.0, 0.5];
    let templates: Vec<[f64; 5]> = (0..k).map(|_| std::array::from_fn(|f| b.u8() as i8 as f64 * scales[f])).collect();
    let drift: [f64; 5] = std::array::from_fn(|f| b.u8() as i8 as f64 * 0.01 * scales[f]);
    // Records that start inside the buffer (a stride of 0 with a huge count claims a few bytes:
    // one record's worth).
    let records = if stride == 0 { n.min(1) } else { n.min(buf.len() / stride as usize + 1) };
    for i in 0..records {
        let t = &templates[i % k];
        let step = (i / k) as f64;
        for (f, off) in offsets.iter().enumerate() {
            if *off >= 0 {
                put(buf, i * stride as usize + *off as usize, scalar, t[f] + drift[f] * step);
            }
        }
    }
    if mode >= 1 && n > 0 {
        for _ in 0..=(b.u8() % 4) {
            let i = b.u16() as usize % n;
            let f = b.u8() as usize % offsets.len();
            let v = SPECIAL[b.u8() as usize % SPECIAL.len()];
            if offsets[f] >= 0 {
                put(buf, i * stride as usize + offsets[f] as usize, scalar, v);
            }
        }
    }
}

fn op_pose(b: &mut Bytes, st: &mut State) {
    let t = timestamp(b, st);
    let p = pose(b, 0.5);
    let null = b.u8() == 0xFF;
    let s = check("liranet_push_pose", liranet_push_pose(st.ctx, t, if null { std::ptr::null() } else { p.as_ptr() }));
    if null {
        assert_eq!(s, LIRANET_STATUS_NULL_POINTER);
    }
    if s == LIRANET_STATUS_OK {
        st.clock = st.clock.max(t);
    }
}

fn op_lidar(b: &mut Bytes, st: &mut State) {
    let t = timestamp(b, st);
    let extrinsic = pose(b, 0.01);
    let (stride, scalar, o) = layout(b, 4);
    let n = count(b);
    let Some(len) = claim(n, stride, scalar, &o[..4]) else { return };
    let mut buf = GuardedBuf::new(len);
    fill(b, buf.as_mut_slice(), n as usize, stride, scalar, &o[..4]);
    let ptr_mode = b.u8();
    let sweep = liranet_lidar_sweep {
        timestamp_us: t,
        extrinsic,
        points: if ptr_mode == 0xFF { std::ptr::null() } else { buf.ptr() as *const c_void },
        num_points: n as usize,
        layout: liranet_lidar_layout { stride, scalar_type: scalar, x_offset: o[0], y_offset: o[1], z_offset: o[2], intensity_offset: o[3] },
    };
    let sp: *const liranet_lidar_sweep = if ptr_mode == 0xFE { std::ptr::null() } else { &sweep };
    let s = check("liranet_push_lidar", liranet_push_lidar(st.ctx, sp));
    if ptr_mode == 0xFE {
        assert_eq!(s, LIRANET_STATUS_NULL_POINTER);
    }
}

fn op_radar(b: &mut Bytes, st: &mut State) {
    let t = timestamp(b, st);
    let sensor_id = match b.u8() % 4 {
        0 | 1 => (b.u8() % 6) as u32,
        2 => b.u8() as u32,
        _ => b.u32(),
    };
    let flags = match b.u8() % 4 {
        0 | 1 => 0,
        2 => LIRANET_RADAR_COMPENSATED,
        _ => b.u32(),
    };
    let extrinsic = pose(b, 0.01);
    let (stride, scalar, o) = layout(b, 5);
    let n = if b.u8() % 4 == 0 { 0 } else { count(b) };
    let Some(len) = claim(n, stride, scalar, &o) else { return };
    let mut buf = GuardedBuf::new(len);
    fill(b, buf.as_mut_slice(), n as usize, stride, scalar, &o);
    let ptr_mode = b.u8();
    let frame = liranet_radar_frame {
        timestamp_us: t,
        sensor_id,
        flags,
        extrinsic,
        points: if ptr_mode == 0xFF { std::ptr::null() } else { buf.ptr() as *const c_void },
        num_points: n as usize,
        layout: liranet_radar_layout { stride, scalar_type: scalar, x_offset: o[0], y_offset: o[1], z_offset: o[2], rcs_offset: o[3], radial_velocity_offset: o[4] },
    };
    let fp: *const liranet_radar_frame = if ptr_mode == 0xFE { std::ptr::null() } else { &frame };
    let s = check("liranet_push_radar", liranet_push_radar(st.ctx, fp));
    if ptr_mode == 0xFE {
        assert_eq!(s, LIRANET_STATUS_NULL_POINTER);
    }
}

fn op_map(b: &mut Bytes, st: &mut State) {
    let dim = |b: &mut Bytes| -> u32 {
        match b.u8() % 4 {
            0 | 1 => (b.u8() % 64) as u32 + 1,
            2 => b.u16() as u32,
            _ => b.u32(),
        }
    };
    let (width, height) = (dim(b), dim(b));
    let channels = if b.u8() % 4 == 0 { b.u8() as u32 } else { st.cfg.map.channels as u32 };
    let dtype = match b.u8() % 5 {
        0 | 1 => LIRANET_MAP_U8,
        2 | 3 => LIRANET_MAP_F32,
        _ => b.u32(),
    };
    let layout = match b.u8() % 5 {
        0 | 1 => LIRANET_MAP_HWC,
        2 | 3 => LIRANET_MAP_CHW,
        _ => b.u32(),
    };
    let meters_per_pixel = match b.u8() % 6 {
        0 => 0.1,
        1 => 0.25,
        2 => 0.5,
        3 => 1.0,
        4 => b.u16() as f64 / 1000.0,
        _ => b.f64(),
    };
    let p = pose(b, 0.5);
    let esz: u128 = if dtype == LIRANET_MAP_F32 { 4 } else { 1 };
    let need = width as u128 * height as u128 * channels as u128 * esz;
    let data_bytes: u128 = match b.u8() % 6 {
        0..=2 => need,
        3 => need.saturating_sub(1 + b.u8() as u128),
        4 => need + b.u8() as u128,
        _ => b.u32() as u128,
    };
    if data_bytes > MAX_BUF as u128 {
        return;
    }
    let mut buf = GuardedBuf::new(data_bytes as usize);
    {
        let d = buf.as_mut_slice();
        match b.u8() % 3 {
            0 => {
                let n = b.u8() as usize;
        let pat = b.take(n);
                if !pat.is_empty() {
                    for (i, x) in d.iter_mut().enumerate() {
                        *x = pat[i % pat.len()];
                    }
                }
            }
            _ => {
                let (a, c) = (b.u8() as usize + 1, b.u8() as usize);
                if dtype == LIRANET_MAP_F32 {
                    for (i, x) in d.chunks_exact_mut(4).enumerate() {
                        x.copy_from_slice(&((((i * a) ^ c) % 256) as f32 / 255.0).to_ne_bytes());
                    }
                    if b.u8() % 4 == 0 && d.len() >= 4 {
                        let i = (b.u32() as usize % (d.len() / 4)) * 4;
                        d[i..i + 4].copy_from_slice(&(SPECIAL[b.u8() as usize % 3] as f32).to_ne_bytes());
                    }
                } else {
                    for (i, x) in d.iter_mut().enumerate() {
                        *x = ((i * a) ^ c) as u8;
                    }
                }
            }
        }
    }
    let null = b.u8();
    let map = liranet_map_raster {
        width,
        height,
        channels,
        dtype,
        layout,
        meters_per_pixel,
        pose: p,
        data: if null == 0xFF { std::ptr::null() } else { buf.ptr() as *const c_void },
        data_bytes: data_bytes as usize,
    };
    let mp: *const liranet_map_raster = if null == 0xFE { std::ptr::null() } else { &map };
    check("liranet_set_map", liranet_set_map(st.ctx, mp));
}

fn tensor(inputs: *const liranet_inputs, which: u32) -> Option<liranet_tensor> {
    let mut t = liranet_tensor { data: std::ptr::null(), dtype: 99, ndim: 99, shape: [7; LIRANET_MAX_DIMS], num_elements: 7 };
    let s = check("liranet_inputs_get_tensor", liranet_inputs_get_tensor(inputs, which, &mut t));
    if which > LIRANET_TENSOR_MAP {
        assert_eq!(s, LIRANET_STATUS_INVALID_ARGUMENT, "unknown tensor id {which}");
        return None;
    }
    assert_eq!(s, LIRANET_STATUS_OK, "get_tensor {which}");
    assert!(t.ndim as usize <= LIRANET_MAX_DIMS && t.ndim >= 1, "tensor {which}: ndim {}", t.ndim);
    let prod: u64 = t.shape[..t.ndim as usize].iter().product();
    assert_eq!(prod, t.num_elements, "tensor {which}: shape {:?} vs num_elements {}", t.shape, t.num_elements);
    assert!(t.shape[t.ndim as usize..].iter().all(|d| *d == 0), "tensor {which}: unused dims not 0: {:?}", t.shape);
    assert_eq!(t.data.is_null(), t.num_elements == 0, "tensor {which}: data NULL iff empty");
    Some(t)
}

fn f32s(t: &liranet_tensor) -> &[f32] {
    assert_eq!(t.dtype, LIRANET_DTYPE_F32);
    if t.num_elements == 0 {
        return &[];
    }
    // SAFETY: the header promises num_elements elements at data until the inputs are destroyed.
    unsafe { std::slice::from_raw_parts(t.data as *const f32, t.num_elements as usize) }
}

fn i32s(t: &liranet_tensor) -> &[i32] {
    assert_eq!(t.dtype, LIRANET_DTYPE_I32);
    if t.num_elements == 0 {
        return &[];
    }
    // SAFETY: as in f32s.
    unsafe { std::slice::from_raw_parts(t.data as *const i32, t.num_elements as usize) }
}

fn op_inputs(b: &mut Bytes, st: &mut State) {
    let t_ref = timestamp(b, st);
    let extra_id = b.u32();
    if b.u8() == 0xFF {
        assert_eq!(check("liranet_compute_inputs", liranet_compute_inputs(st.ctx, t_ref, std::ptr::null_mut())), LIRANET_STATUS_NULL_POINTER);
        return;
    }
    let mut inputs: *mut liranet_inputs = std::ptr::dangling_mut();
    let s = check("liranet_compute_inputs", liranet_compute_inputs(st.ctx, t_ref, &mut inputs));
    if s != LIRANET_STATUS_OK {
        assert!(inputs.is_null(), "failed compute_inputs must set *out_inputs to NULL");
        return;
    }
    let cfg = &st.cfg;
    let dims = cfg.dims();
    // SAFETY: liranet_inputs_info is plain old data.
    let mut info: liranet_inputs_info = unsafe { std::mem::zeroed() };
    assert_eq!(check("liranet_inputs_get_info", liranet_inputs_get_info(inputs, &mut info)), LIRANET_STATUS_OK);
    assert_eq!(info.t_ref_us, t_ref);
    assert_eq!(info.lidar_sweeps as usize, cfg.lidar.sweeps);
    assert!(info.lidar_sweeps_present >= 1 && info.lidar_sweeps_present <= info.lidar_sweeps, "lidar slots {}/{}", info.lidar_sweeps_present, info.lidar_sweeps);
    assert_ne!(info.lidar_timestamps_us[0], i64::MIN, "slot 0 must hold a sweep");
    let present = info.lidar_timestamps_us[..info.lidar_sweeps as usize].iter().filter(|t| **t != i64::MIN).count();
    assert_eq!(present, info.lidar_sweeps_present as usize);
    assert_eq!(info.lidar_sweeps_present < info.lidar_sweeps, info.degraded & LIRANET_DEGRADED_LIDAR_SLOTS_MISSING != 0, "LIDAR_SLOTS_MISSING flag vs slots present");
    let all = LIRANET_DEGRADED_NO_RADAR | LIRANET_DEGRADED_RADAR_STALE | LIRANET_DEGRADED_LIDAR_SLOTS_MISSING | LIRANET_DEGRADED_NO_MAP | LIRANET_DEGRADED_POSE_EXTRAPOLATED;
    assert_eq!(info.degraded & !all, 0, "unknown degraded bits {:#x}", info.degraded);
    assert_eq!(info.map_present == 0, info.degraded & LIRANET_DEGRADED_NO_MAP != 0, "NO_MAP flag vs map_present");
    assert_eq!(info.pose_extrapolated_us > 0, info.degraded & LIRANET_DEGRADED_POSE_EXTRAPOLATED != 0, "POSE_EXTRAPOLATED flag vs pose_extrapolated_us {}", info.pose_extrapolated_us);
    assert!(info.pose_extrapolated_us >= 0);
    assert_eq!(info.radar_sweeps as usize, if cfg.radar.enabled { cfg.radar.sweeps } else { 0 });
    assert!(info.radars_known as usize <= LIRANET_MAX_RADARS);
    assert!(info.radar_sensors <= info.radars_known, "radar_sensors {} > radars_known {}", info.radar_sensors, info.radars_known);
    let ids = &info.radar_ids[..info.radars_known as usize];
    assert!(ids.windows(2).all(|w| w[0] < w[1]), "radar ids not increasing: {ids:?}");
    let stale = info.radar_stale[..info.radars_known as usize].iter().any(|s| *s != 0);
    assert!(info.radar_stale.iter().all(|s| *s <= 1));
    assert_eq!(stale, info.degraded & LIRANET_DEGRADED_RADAR_STALE != 0, "RADAR_STALE flag vs per-radar stale");
    if !cfg.radar.enabled {
        assert_eq!(info.degraded & (LIRANET_DEGRADED_NO_RADAR | LIRANET_DEGRADED_RADAR_STALE), 0, "radar flags with radar disabled");
    }

    let occ = tensor(inputs, LIRANET_TENSOR_LIDAR_OCCUPANCY).unwrap();
    assert_eq!(&occ.shape[..3], &[(cfg.lidar.sweeps * dims.z_bins) as u64, dims.height as u64, dims.width as u64]);
    let occ = f32s(&occ);
    assert!(occ.iter().all(|v| *v == 0.0 || *v == 1.0), "occupancy is not binary");
    let pts = tensor(inputs, LIRANET_TENSOR_RADAR_POINTS).unwrap();
    let n_pts = pts.shape[0];
    let pts = f32s(&pts);
    assert!(pts.iter().all(|v| v.is_finite()), "non-finite radar point feature");
    let sweep = tensor(inputs, LIRANET_TENSOR_RADAR_POINT_SWEEP).unwrap();
    assert_eq!(sweep.num_elements, n_pts);
    let m = info.radar_sweeps as i32;
    assert!(i32s(&sweep).iter().all(|s| (0..m.max(1)).contains(s)), "radar point sweep out of range");
    let per_sweep: u64 = info.radar_points_per_sweep[..info.radar_sweeps as usize].iter().sum();
    assert_eq!(per_sweep, n_pts, "radar_points_per_sweep does not sum to the points tensor's rows");
    let index = tensor(inputs, LIRANET_TENSOR_RADAR_INDEX).unwrap();
    let index = i32s(&index);
    assert!(index.iter().all(|i| *i >= -1 && (*i as i64) < n_pts as i64), "radar index out of range");
    let feats = tensor(inputs, LIRANET_TENSOR_RADAR_FEATURES).unwrap();
    let feats = f32s(&feats);
    assert_eq!(feats.len(), index.len() * 7);
    assert!(feats.iter().all(|v| v.is_finite()), "non-finite radar edge feature");
    for (k, i) in index.iter().enumerate() {
        if *i == -1 {
            assert!(feats[k * 7..k * 7 + 7].iter().all(|v| *v == 0.0), "features not zero where the index is -1");
        }
    }
    let map = tensor(inputs, LIRANET_TENSOR_MAP).unwrap();
    assert_eq!(&map.shape[..3], &[cfg.map.channels as u64, dims.height as u64, dims.width as u64]);
    let map = f32s(&map);
    assert!(map.iter().all(|v| v.is_finite()), "non-finite map tensor value");
    if info.map_present == 0 {
        assert!(map.iter().all(|v| *v == 0.0), "map tensor not zeros without a map");
    }
    tensor(inputs, extra_id.max(LIRANET_TENSOR_MAP + 1));
    assert_eq!(check("liranet_inputs_get_info", liranet_inputs_get_info(inputs, std::ptr::null_mut())), LIRANET_STATUS_NULL_POINTER);
    liranet_inputs_destroy(inputs);
}

fn op_run(b: &mut Bytes, st: &mut State) {
    let t_ref = timestamp(b, st);
    let mut r: *mut liranet_result = std::ptr::dangling_mut();
    let s = check("liranet_run", liranet_run(st.ctx, t_ref, &mut r));
    assert_ne!(s, LIRANET_STATUS_OK, "a context without weights cannot run");
    assert!(r.is_null());
}

fn op_get_config(b: &mut Bytes, st: &mut State) {
    let mut len = usize::MAX;
    let s = check("liranet_context_get_config", liranet_context_get_config(st.ctx, std::ptr::null_mut(), 0, &mut len));
    assert_eq!(s, LIRANET_STATUS_BUFFER_TOO_SMALL);
    let cap = match b.u8() % 4 {
        0 => len,
        1 => len + 1,
        2 => b.u16() as usize,
        _ => len + 1 + b.u8() as usize,
    };
    let mut buf = vec![0x55u8; cap];
    let mut len2 = 0usize;
    let s = check("liranet_context_get_config", liranet_context_get_config(st.ctx, buf.as_mut_ptr() as *mut c_char, cap, &mut len2));
    assert_eq!(len2, len);
    if cap > len {
        assert_eq!(s, LIRANET_STATUS_OK);
        assert_eq!(buf[len], 0, "config not NUL-terminated");
        let json = std::str::from_utf8(&buf[..len]).expect("config JSON is UTF-8");
        let back = Config::from_json(json).expect("the effective config parses back");
        assert_eq!(back, st.cfg, "get_config round trip");
    } else {
        assert_eq!(s, LIRANET_STATUS_BUFFER_TOO_SMALL);
    }
}

fn op_last_error(b: &mut Bytes, st: &mut State) {
    let cap = b.u8() as usize;
    let mut buf = vec![0x55u8; cap];
    let n = liranet_context_last_error(st.ctx, if cap == 0 { std::ptr::null_mut() } else { buf.as_mut_ptr() as *mut c_char }, cap);
    if cap > 0 {
        let z = buf.iter().position(|c| *c == 0).expect("last_error NUL-terminates within capacity");
        assert_eq!(z, n.min(cap - 1));
    }
}

fn op_recreate(st: &mut State) -> bool {
    assert_eq!(check("liranet_context_destroy", liranet_context_destroy(st.ctx)), LIRANET_STATUS_OK);
    let dead = st.ctx;
    let p = rigid(0.0, 0.0, 0.0, [0.0; 3]);
    assert_eq!(check("push on a destroyed context", liranet_push_pose(dead, 0, p.as_ptr())), LIRANET_STATUS_INVALID_CONTEXT);
    assert_eq!(check("destroy twice", liranet_context_destroy(dead)), LIRANET_STATUS_INVALID_CONTEXT);
    assert_eq!(liranet_context_last_error(dead, std::ptr::null_mut(), 0), 0);
    match State::create(st.json.clone(), st.cfg.clone()) {
        Some(n) => {
            *st = n;
            true
        }
        None => panic!("re-creating a context with a config that worked failed: {}", liranet_fuzz::last_error()),
    }
}

fuzz_target!(|data: &[u8]| {
    let presets = presets();
    let mut b = Bytes::new(data);
    let sel = b.u8() as usize;
    let (json, cfg) = if sel % 8 < presets.len() {
        let p = &presets[sel % 8];
        (p.json.clone(), p.cfg.clone())
    } else {
        let n = b.u16() as usize % 4096;
        let text = b.take(n);
        let Ok(c) = CString::new(text) else { return };
        let Ok(s) = c.to_str() else { return };
        let Ok(cfg) = Config::from_json(s) else { return };
        let d = cfg.dims();
        if cfg.lidar.sweeps * d.z_bins * d.height * d.width > MAX_CELLS || cfg.radar.sweeps * d.radar_height * d.radar_width * cfg.radar.neighbors > MAX_CELLS || cfg.device != liranet::config::DeviceKind::Cpu {
            return;
        }
        (Some(c), cfg)
    };
    let Some(mut st) = State::create(json, cfg) else {
        panic!("a config that validates was refused at creation: {}", liranet_fuzz::last_error());
    };
    for _ in 0..MAX_OPS {
        if b.is_empty() {
            break;
        }
        match b.u8() % 12 {
            0 | 1 => op_pose(&mut b, &mut st),
            2 | 3 => op_lidar(&mut b, &mut st),
            4 | 5 => op_radar(&mut b, &mut st),
            6 => op_map(&mut b, &mut st),
            7 | 8 => op_inputs(&mut b, &mut st),
            9 => match b.u8() % 3 {
                0 => op_run(&mut b, &mut st),
                1 => op_get_config(&mut b, &mut st),
                _ => op_last_error(&mut b, &mut st),
            },
            10 => {
                // Bulk poses: a trajectory at a rate from the input, cheap to describe.
                let n = b.u8() as i64 % 64 + 1;
                let dt = b.u16() as i64 + 1;
                let (vx, yr) = (b.u8() as i8 as f64 * 0.5, b.u8() as i8 as f64 * 0.01);
                let t0 = st.clock;
                for k in 0..n {
                    let t = t0.wrapping_add(k * dt);
                    let s = t as f64 * 1e-6;
                    let p = rigid(0.0, 0.0, yr * s, [vx * s, 0.0, 0.0]);
                    if check("liranet_push_pose", liranet_push_pose(st.ctx, t, p.as_ptr())) == LIRANET_STATUS_OK {
                        st.clock = st.clock.max(t);
                    }
                }
            }
            _ => {
                if !op_recreate(&mut st) {
                    return;
                }
            }
        }
    }
    assert_eq!(check("liranet_context_destroy", liranet_context_destroy(st.ctx)), LIRANET_STATUS_OK);
    let _: liranet_status = LIRANET_STATUS_OK;
});
