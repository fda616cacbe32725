//! The config JSON at `liranet_context_create`, and the effective config's round trip.
//!
//! The input (NUL-terminated by the harness; inputs with an interior NUL are skipped, as C cannot
//! pass them) is the `config_json` of `liranet_context_create` with a NULL weights path. Any
//! status is fine except `LIRANET_STATUS_INTERNAL`; on failure `*out_ctx` must be NULL and the
//! thread's last error set. On success the effective config from `liranet_context_get_config`
//! must be NUL-terminated UTF-8 JSON that creates an identical context (a fixed point:
//! get_config of the re-created context is byte-identical), and must agree with what
//! `Config::from_json` makes of the input.
//!
//! Configs whose grids need more than `MAX_CELLS` cells are not created (they are valid, but a
//! context allocates its grids and one execution would take seconds): `Config::from_json` alone
//! is run on them.

#![no_main]

use std::ffi::{CString, c_char};

use libfuzzer_sys::fuzz_target;
use liranet::Config;
use liranet::ffi::context::*;
use liranet::ffi::status::liranet_status::*;
use liranet_fuzz::{check, install_log_sink, last_error};

const MAX_CELLS: usize = 20_000_000;

fn get_config(ctx: *const liranet_context) -> String {
    let mut len = 0usize;
    assert_eq!(check("get_config", liranet_context_get_config(ctx, std::ptr::null_mut(), 0, &mut len)), LIRANET_STATUS_BUFFER_TOO_SMALL);
    let mut buf = vec![0xAAu8; len + 1];
    assert_eq!(check("get_config", liranet_context_get_config(ctx, buf.as_mut_ptr() as *mut c_char, buf.len(), &mut len)), LIRANET_STATUS_OK);
    assert_eq!(buf[len], 0, "get_config: no NUL");
    buf.truncate(len);
    String::from_utf8(buf).expect("get_config: not UTF-8")
}

fuzz_target!(init: install_log_sink(), |data: &[u8]| {
    let Ok(c) = CString::new(data) else { return };
    // What the library's parser says, and the grid size it implies.
    let parsed = std::str::from_utf8(data).ok().map(Config::from_json);
    if let Some(Ok(cfg)) = &parsed {
        let d = cfg.dims();
        let lidar = cfg.lidar.sweeps * d.z_bins * d.height * d.width;
        let radar = cfg.radar.sweeps * d.radar_height * d.radar_width * cfg.radar.neighbors;
        if lidar > MAX_CELLS || radar > MAX_CELLS || cfg.device != liranet::config::DeviceKind::Cpu {
            return;
        }
    }
    let mut ctx: *mut liranet_context = std::ptr::dangling_mut();
    let s = check("liranet_context_create", liranet_context_create(c.as_ptr(), std::ptr::null(), &mut ctx));
    match &parsed {
        None => assert_eq!(s, LIRANET_STATUS_CONFIG_PARSE, "non-UTF-8 config"),
        Some(Err(_)) => assert!(s == LIRANET_STATUS_CONFIG_PARSE || s == LIRANET_STATUS_CONFIG_INVALID, "refused config: status {s:?}"),
        Some(Ok(_)) => assert_eq!(s, LIRANET_STATUS_OK, "a config that validates was refused: {}", last_error()),
    }
    if s != LIRANET_STATUS_OK {
        assert!(ctx.is_null(), "failed create must set *out_ctx to NULL");
        assert!(!last_error().is_empty(), "failed create without a message");
        return;
    }
    let Some(Ok(cfg)) = parsed else { unreachable!() };
    let json = get_config(ctx);
    let back = Config::from_json(&json).unwrap_or_else(|e| panic!("the effective config does not parse back: {e}\n{json}"));
    assert_eq!(back, cfg, "effective config differs from the parsed input");
    let c2 = CString::new(json.clone()).expect("effective config has a NUL");
    let mut ctx2: *mut liranet_context = std::ptr::null_mut();
    assert_eq!(check("re-create", liranet_context_create(c2.as_ptr(), std::ptr::null(), &mut ctx2)), LIRANET_STATUS_OK, "the effective config is refused: {}", last_error());
    assert_eq!(get_config(ctx2), json, "get_config is not a fixed point");
    assert_eq!(liranet_context_destroy(ctx2), LIRANET_STATUS_OK);
    assert_eq!(liranet_context_destroy(ctx), LIRANET_STATUS_OK);
});
