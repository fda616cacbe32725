"""A PyTorch replica of liranet's network (src/model/network.rs, src/model/radar.rs,
src/model/roi.rs), built from a weights file's own metadata config and tensors.

Every tensor of the file is used, under an explicit name map, with its shape checked against the
shape the config implies; a tensor missing, left over, or of another shape is an error. The
layers are those of the Rust network:

- lidar and map stems: three 3×3 stride-2 Conv+ReLU each (multi-scale features at 1/2, 1/4, 1/8);
- radar branch (when `radar_sweeps` > 0): per sweep a spatial MLP g^m (Linear, ReLU, Linear) on
  the associated slots, summed into their active cell (index_add), the per-sweep features
  concatenated and fused by the temporal MLP on the active cells, every other cell taking the
  temporal MLP's value for an all-zero input; resampled (nearest) to the backbone grid, then two
  3×3 stride-2 Conv+ReLU for the coarser scales;
- three inception blocks (branches at 1×, 2×, 4× down-sampling, nearest up-sampling back,
  concatenation, 1×1 fuse + ReLU), the first taking the concatenated multi-scale stem features;
- the feature pyramid (1×1 laterals, top-down nearest up-sampling, ReLU on the finest level);
- the detection header (3×3 Conv+ReLU, 1×1 to 7 channels);
- the trajectory header on rotated ROI crops (grid_sample, bilinear, zero padding,
  align_corners=False), two 3×3 stride-2 Conv+ReLU, Linear+ReLU, Linear, MultiPath anchors.

burn's Linear stores its weight as [in, out]; torch's as [out, in]: the map transposes them.
burn's nearest interpolation with an output size takes source index floor(o · in / out), as
torch's `mode="nearest"` does.
"""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

DET_CHANNELS = 7
RADAR_FEATURE_DIM = 7

_NP_DTYPES = {"F32": np.float32, "F64": np.float64, "I64": np.int64, "I32": np.int32, "U8": np.uint8}

# LiRaNetConfig's defaults (src/model/network.rs), for keys a file's metadata may lack.
_DEFAULTS = {
    "radar_channels": 4,
    "radar_spatial": 8,
    "radar_hidden": None,
    "radar_temporal": None,
    "lidar_stem": [32, 48, 64],
    "map_stem": 8,
    "blocks": [32, 48, 64],
    "branch": 24,
    "features": 32,
    "waypoints": 6,
    "modes": 1,
    "trajectory": None,
    "roi_size_m": 40.0,
    "roi_samples": 21,
    "scale_calibration": None,
}


def read_safetensors(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """All tensors of a safetensors file as numpy arrays, and its metadata."""
    data = Path(path).read_bytes()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + n])
    meta = header.pop("__metadata__", {}) or {}
    body = memoryview(data)[8 + n :]
    out = {}
    for name, t in header.items():
        a, b = t["data_offsets"]
        dtype = _NP_DTYPES[t["dtype"]]
        out[name] = np.frombuffer(body[a:b], dtype=dtype).reshape(t["shape"]).copy()
    return out, meta


def network_config(meta: dict[str, str]) -> dict:
    """The network config of a weights file's metadata, with the Rust defaults filled in."""
    if meta.get("liranet.format_version") != "1":
        raise ValueError(f"not a liranet weights file of format 1: {meta.get('liranet.format_version')!r}")
    cfg = dict(_DEFAULTS)
    cfg.update(json.loads(meta["liranet.network"]))
    if cfg["radar_hidden"] is None:
        cfg["radar_hidden"] = cfg["radar_spatial"]
    if cfg["radar_temporal"] is None:
        cfg["radar_temporal"] = cfg["radar_channels"]
    if cfg["trajectory"] is None:
        cfg["trajectory"] = "mtp" if cfg["modes"] > 1 else "single"
    return cfg


class ConvRelu(nn.Module):
    def __init__(self, cin: int, cout: int, k: int, stride: int):
        super().__init__()
        self.conv = nn.Conv2d(cin, cout, k, stride=stride, padding=k // 2)

    def forward(self, x):
        return F.relu(self.conv(x))


def upsample(x, hw):
    if x.shape[2] == hw[0] and x.shape[3] == hw[1]:
        return x
    return F.interpolate(x, size=hw, mode="nearest")


class Inception(nn.Module):
    def __init__(self, cin, branch: int, cout: int, multi_scale_input: bool):
        super().__init__()
        s = 1 if multi_scale_input else 2
        self.b1 = ConvRelu(cin[0], branch, 3, 1)
        self.b2 = ConvRelu(cin[1], branch, 3, s)
        self.b4a = ConvRelu(cin[2], branch, 3, s)
        self.b4b = None if multi_scale_input else ConvRelu(branch, branch, 3, 2)
        self.fuse = nn.Conv2d(3 * branch, cout, 1)

    def forward(self, x1, x2, x4):
        hw = (x1.shape[2], x1.shape[3])
        a = self.b1(x1)
        b = upsample(self.b2(x2), hw)
        c = self.b4a(x4)
        if self.b4b is not None:
            c = self.b4b(c)
        c = upsample(c, hw)
        return F.relu(self.fuse(torch.cat([a, b, c], 1)))


class SpatialMlp(nn.Module):
    def __init__(self, cin: int, hidden: int, cout: int):
        super().__init__()
        self.l1 = nn.Linear(cin, hidden)
        self.l2 = nn.Linear(hidden, cout)

    def forward(self, x):
        return self.l2(F.relu(self.l1(x)))


class RadarFeatures(nn.Module):
    """Eq. 1 and the temporal MLP on the sparse slots (src/model/radar.rs)."""

    def __init__(self, sweeps: int, hidden: int, spatial: int, temporal_hidden: int, out: int):
        super().__init__()
        self.spatial = nn.ModuleList([SpatialMlp(RADAR_FEATURE_DIM, hidden, spatial) for _ in range(sweeps)])
        self.t1 = nn.Linear(sweeps * spatial, temporal_hidden)
        self.t2 = nn.Linear(temporal_hidden, out)
        self.spatial_dim = spatial

    def temporal(self, x):
        return self.t2(F.relu(self.t1(x)))

    def forward(self, radar: dict):
        """`radar`: batch, height, width, active, cells ([U] long or None), sweeps (per sweep
        None or (features [S, 7], cell [S] long)) → [B, R, Hr, Wr]."""
        m = len(self.spatial)
        assert len(radar["sweeps"]) == m, f"radar batch has {len(radar['sweeps'])} sweeps, the module {m}"
        c = self.spatial_dim
        b, h, w = radar["batch"], radar["height"], radar["width"]
        dev = self.t1.weight.device
        background = self.temporal(torch.zeros(1, m * c, device=dev))  # [1, R]
        r = background.shape[1]
        dense = torch.zeros(b * h * w, r, device=dev) + background
        cells, u = radar["cells"], radar["active"]
        if cells is not None and u > 0:
            per_sweep = []
            for i, s in enumerate(radar["sweeps"]):
                z = torch.zeros(u, c, device=dev)
                if s is not None:
                    feats, cell = s
                    z = z.index_add(0, cell, self.spatial[i](feats))
                per_sweep.append(z)
            fused = self.temporal(torch.cat(per_sweep, 1))  # [U, R]
            dense = dense.index_add(0, cells, fused - background)
        return dense.reshape(b, h, w, r).permute(0, 3, 1, 2)


class LiRaNet(nn.Module):
    def __init__(self, cfg: dict):
        super().__init__()
        self.cfg = cfg
        l1, l2, l3 = cfg["lidar_stem"]
        m = cfg["map_stem"]
        self.has_radar = cfg["radar_sweeps"] > 0
        r = cfg["radar_channels"] if self.has_radar else 0
        c_in = [l1 + m + r, l2 + m + r, l3 + m + r]
        c1, c2, c3 = cfg["blocks"]
        f, s, br = cfg["features"], cfg["roi_samples"], cfg["branch"]
        self.lidar = nn.ModuleList([ConvRelu(cfg["lidar_channels"], l1, 3, 2), ConvRelu(l1, l2, 3, 2), ConvRelu(l2, l3, 3, 2)])
        self.map = nn.ModuleList([ConvRelu(cfg["map_channels"], m, 3, 2), ConvRelu(m, m, 3, 2), ConvRelu(m, m, 3, 2)])
        if self.has_radar:
            self.radar = RadarFeatures(cfg["radar_sweeps"], cfg["radar_hidden"], cfg["radar_spatial"], cfg["radar_temporal"], r)
            self.radar_down = nn.ModuleList([ConvRelu(r, r, 3, 2), ConvRelu(r, r, 3, 2)])
        else:
            self.radar = None
            self.radar_down = nn.ModuleList()
        self.block1 = Inception(c_in, br, c1, True)
        self.down2 = ConvRelu(c1, c2, 3, 2)
        self.block2 = Inception([c2, c2, c2], br, c2, False)
        self.down3 = ConvRelu(c2, c3, 3, 2)
        self.block3 = Inception([c3, c3, c3], br, c3, False)
        self.lateral = nn.ModuleList([nn.Conv2d(c1, f, 1), nn.Conv2d(c2, f, 1), nn.Conv2d(c3, f, 1)])
        self.det_hidden = ConvRelu(f, f, 3, 1)
        self.det_out = nn.Conv2d(f, DET_CHANNELS, 1)
        self.traj_c1 = ConvRelu(f, f, 3, 2)
        self.traj_c2 = ConvRelu(f, 2 * f, 3, 2)
        q = -(-s // 4)
        self.traj_fc = nn.Linear(2 * f * q * q, 256)
        self.traj_out = nn.Linear(256, cfg["modes"] * (cfg["waypoints"] * 4 + 1))
        if cfg["trajectory"] == "multipath":
            self.register_buffer("anchors", torch.zeros(cfg["modes"], cfg["waypoints"], 2))
        else:
            self.anchors = None

    # ---- weights ------------------------------------------------------------------------------

    def name_map(self):
        """(file tensor name, torch tensor, kind) for every tensor the network needs; kind
        "same" copies as is, "linear_t" transposes burn's [in, out] into torch's [out, in]."""
        entries = []

        def conv(prefix, c: nn.Conv2d):
            entries.append((f"{prefix}.weight", c.weight, "same"))
            entries.append((f"{prefix}.bias", c.bias, "same"))

        def convrelu(prefix, m: ConvRelu):
            conv(f"{prefix}.conv", m.conv)

        def linear(prefix, l: nn.Linear):
            entries.append((f"{prefix}.weight", l.weight, "linear_t"))
            entries.append((f"{prefix}.bias", l.bias, "same"))

        for i, m in enumerate(self.lidar):
            convrelu(f"lidar.{i}", m)
        for i, m in enumerate(self.map):
            convrelu(f"map.{i}", m)
        if self.radar is not None:
            for i, g in enumerate(self.radar.spatial):
                linear(f"radar.spatial.{i}.l1", g.l1)
                linear(f"radar.spatial.{i}.l2", g.l2)
            linear("radar.t1", self.radar.t1)
            linear("radar.t2", self.radar.t2)
        for i, m in enumerate(self.radar_down):
            convrelu(f"radar_down.{i}", m)
        for name in ("block1", "block2", "block3"):
            blk = getattr(self, name)
            convrelu(f"{name}.b1", blk.b1)
            convrelu(f"{name}.b2", blk.b2)
            convrelu(f"{name}.b4a", blk.b4a)
            if blk.b4b is not None:
                convrelu(f"{name}.b4b", blk.b4b)
            conv(f"{name}.fuse", blk.fuse)
        convrelu("down2", self.down2)
        convrelu("down3", self.down3)
        for i, c in enumerate(self.lateral):
            conv(f"lateral.{i}", c)
        convrelu("det_hidden", self.det_hidden)
        conv("det_out", self.det_out)
        convrelu("traj_c1", self.traj_c1)
        convrelu("traj_c2", self.traj_c2)
        linear("traj_fc", self.traj_fc)
        linear("traj_out", self.traj_out)
        if self.anchors is not None:
            entries.append(("anchors", self.anchors, "same"))
        return entries

    @torch.no_grad()
    def load_tensors(self, tensors: dict[str, np.ndarray]) -> list[str]:
        """Copies every mapped tensor from `tensors`, checking shapes and that every file tensor
        is used; returns the names used."""
        entries = self.name_map()
        names = [e[0] for e in entries]
        assert len(set(names)) == len(names), "duplicate names in the map"
        missing = [n for n in names if n not in tensors]
        unused = sorted(set(tensors) - set(names))
        if missing or unused:
            raise ValueError(f"weights do not match the config: missing {missing}, unexpected {unused}")
        for name, param, kind in entries:
            a = tensors[name]
            if a.dtype != np.float32:
                raise ValueError(f"{name}: dtype {a.dtype}, liranet weights are F32")
            want = tuple(param.shape)
            if kind == "linear_t":
                want = (want[1], want[0])
            if tuple(a.shape) != want:
                raise ValueError(f"{name}: shape {list(a.shape)}, the config implies {list(want)}")
            t = torch.from_numpy(a)
            if kind == "linear_t":
                t = t.t()
            param.copy_(t)
        return names

    # ---- forward ------------------------------------------------------------------------------

    def forward(self, lidar, radar, map):
        """Dense forward: lidar [B, L·Z, H, W], radar (dict, see RadarFeatures.forward; ignored
        when radar is off), map [B, C, H, W] → (det [B, 7, H/2, W/2], features [B, F, H/2, W/2])."""
        l1 = self.lidar[0](lidar)
        l2 = self.lidar[1](l1)
        l3 = self.lidar[2](l2)
        m1 = self.map[0](map)
        m2 = self.map[1](m1)
        m3 = self.map[2](m2)
        hw1 = (l1.shape[2], l1.shape[3])
        x1, x2, x3 = [l1, m1], [l2, m2], [l3, m3]
        if self.radar is not None and radar is not None:
            r1 = upsample(self.radar(radar), hw1)
            r2 = self.radar_down[0](r1)
            r3 = self.radar_down[1](r2)
            x1.append(r1)
            x2.append(r2)
            x3.append(r3)
        b1 = self.block1(torch.cat(x1, 1), torch.cat(x2, 1), torch.cat(x3, 1))
        d2 = self.down2(b1)
        b2 = self.block2(d2, d2, d2)
        d3 = self.down3(b2)
        b3 = self.block3(d3, d3, d3)
        p3 = self.lateral[2](b3)
        p2 = self.lateral[1](b2) + upsample(p3, (b2.shape[2], b2.shape[3]))
        p1 = F.relu(self.lateral[0](b1) + upsample(p2, hw1))
        det = self.det_out(self.det_hidden(p1))
        return det, p1

    def roi_grid(self, rois: np.ndarray, extent: dict) -> torch.Tensor:
        """Sampling grid [1, N·S, S, 2] of the rotated crops of `rois` [N, 3] (x, y, yaw; f64),
        computed in f64 and rounded to f32 as src/model/roi.rs does."""
        size, s = float(self.cfg["roi_size_m"]), int(self.cfg["roi_samples"])
        step = size / s
        k = np.arange(s, dtype=np.float64)
        v = (-size / 2.0 + (k + 0.5) * step)[:, None]  # rows
        u = (-size / 2.0 + (k + 0.5) * step)[None, :]  # columns
        out = np.empty((len(rois), s, s, 2), dtype=np.float32)
        for n, (x0, y0, yaw) in enumerate(rois):
            cs, sn = math.cos(yaw), math.sin(yaw)
            x = x0 + cs * u - sn * v
            y = y0 + sn * u + cs * v
            out[n, :, :, 0] = 2.0 * (x - extent["x_min"]) / (extent["x_max"] - extent["x_min"]) - 1.0
            out[n, :, :, 1] = 2.0 * (y - extent["y_min"]) / (extent["y_max"] - extent["y_min"]) - 1.0
        return torch.from_numpy(out.reshape(1, len(rois) * s, s, 2))

    def trajectories(self, features, extent: dict, rois: np.ndarray):
        """Trajectory header on the ROIs (all of batch image 0) → (waypoints [N, modes, T, 4],
        mode logits [N, modes])."""
        n, m, t = len(rois), self.cfg["modes"], self.cfg["waypoints"]
        s = int(self.cfg["roi_samples"])
        c = features.shape[1]
        grid = self.roi_grid(rois, extent).to(features.device)
        crops = F.grid_sample(features[0:1], grid, mode="bilinear", padding_mode="zeros", align_corners=False)
        crops = crops.reshape(c, n, s, s).permute(1, 0, 2, 3)
        x = self.traj_c2(self.traj_c1(crops))
        x = F.relu(self.traj_fc(x.reshape(n, -1)))
        out = self.traj_out(x)
        wp = out[:, : m * t * 4].reshape(n, m, t, 4)
        if self.anchors is not None:
            wp = torch.cat([wp[..., 0:2] + self.anchors.reshape(1, m, t, 2), wp[..., 2:4]], 3)
        return wp, out[:, m * t * 4 : m * (t * 4 + 1)]


def build(weights: str | Path) -> tuple[LiRaNet, dict, list[str]]:
    """The replica of a weights file: (network in eval mode, its config, the tensor names used)."""
    tensors, meta = read_safetensors(weights)
    cfg = network_config(meta)
    net = LiRaNet(cfg)
    used = net.load_tensors(tensors)
    return net.eval(), cfg, used


def load_dump(folder: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    """A forward dump of tools/examples/forward_dump.rs: (tensors, manifest)."""
    folder = Path(folder)
    tensors, _ = read_safetensors(folder / "dump.safetensors")
    manifest = json.loads((folder / "manifest.json").read_text())
    for name, info in manifest["tensors"].items():
        assert list(tensors[name].shape) == info["shape"], f"{name}: shape {tensors[name].shape} vs manifest {info['shape']}"
    return tensors, manifest


def dump_inputs(tensors: dict[str, np.ndarray], manifest: dict):
    """(lidar, radar dict or None, map) torch inputs of a dump."""
    lidar = torch.from_numpy(tensors["lidar"])
    map_ = torch.from_numpy(tensors["map"])
    r = manifest.get("radar")
    radar = None
    if r is not None:
        sweeps = []
        for m in range(r["sweeps"]):
            if r["sweep_present"][m]:
                sweeps.append((torch.from_numpy(tensors[f"radar.sweep{m}.features"]), torch.from_numpy(tensors[f"radar.sweep{m}.cell"])))
            else:
                sweeps.append(None)
        cells = torch.from_numpy(tensors["radar.cells"]) if "radar.cells" in tensors else None
        radar = {"batch": r["batch"], "height": r["height"], "width": r["width"], "active": r["active"], "cells": cells, "sweeps": sweeps}
    return lidar, radar, map_
