#!/usr/bin/env python3
"""Checks liranet's reading of a nuScenes-format dataset against the official nuscenes-devkit.

Inputs: the dataroot and version, and the JSON that `liranet dataset stats` and
`liranet dataset dump` printed for it. Compared, all within float32 tolerance:
  - row counts of the 13 tables, sample_data per channel;
  - per lidar / radar file: filename, timestamp, keyframe flag, ego pose (ego_pose table),
    point count (LidarPointCloud.from_file; RadarPointCloud.from_file with the default filters
    and with RadarPointCloud.disable_filters()) and the sums of every value column (lidar x y z
    intensity; radar x y z rcs vx vy vx_comp vy_comp, all points);
  - per keyframe: the LIDAR_TOP sample_data, and every box of the paper's vehicle class
    (car, truck, bus.bendy, bus.rigid, trailer, construction) from NuScenes.get_sample_data —
    which returns them in the lidar frame — taken into the ego frame with the lidar's
    calibrated_sensor: centre, size (w, l, h), yaw;
  - futures: PredictHelper.get_future_for_agent(…, seconds=3, in_agent_frame=False) returns
    the raw positions of the instance's next keyframe annotations (no interpolation; on a 2 Hz
    grid row i is +0.5·(i+1) s). liranet interpolates to t + 0.5·k s; on the grid both agree, and
    liranet has a point exactly where the devkit has a row;
  - the stats: scenes, samples, annotations, vehicle_annotations, sample_data per channel,
    radar_points per channel (all / default_filtered), lidar_points.
Exit status 1 on any mismatch (the first ones are printed).
"""
import argparse
import json
import math
import os
import sys
from importlib.metadata import version as pkg_version

import numpy as np
from nuscenes.nuscenes import NuScenes
from nuscenes.prediction import PredictHelper
from nuscenes.utils.data_classes import LidarPointCloud, RadarPointCloud
from pyquaternion import Quaternion

VEHICLES = {"vehicle.car", "vehicle.truck", "vehicle.bus.bendy", "vehicle.bus.rigid", "vehicle.trailer", "vehicle.construction"}
TABLES = ["scene", "sample", "sample_data", "ego_pose", "calibrated_sensor", "sensor", "log", "map",
          "sample_annotation", "instance", "category", "attribute", "visibility"]
POS_TOL = 1e-4   # m: float32 resolution at ~1 km
ANG_TOL = 1e-5   # rad
Q_TOL = 1e-6

errors = []
checked = {"sums": 0, "files": 0, "boxes": 0, "futures": 0, "future_points": 0}


def fail(msg):
    errors.append(msg)


def close(a, b, tol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def check_sums(name, points, rows, mine):
    """Column sums of every point (the devkit's array rows `rows`) against liranet's."""
    for r, m in zip(rows, mine):
        col = points[r] if points.shape[1] else np.zeros(0)
        want = float(col.sum())
        if abs(want - m) > 1e-6 * (float(np.abs(col).sum()) + 1.0):
            fail(f"{name}: sum of devkit row {r} is {want}, liranet's {m}")
    checked["sums"] += 1


def check_future(nusc, helper, tok, v, kf):
    """liranet's future (global x, y at t0 + 0.5·k s, k = 1..6) against the devkit's raw rows.

    The devkit's rows are the next annotations' positions (PredictHelper, seconds=3); with their
    sample times they are interpolated linearly at the grid times — on a 2 Hz grid that is row
    k−1 itself. A liranet point beyond the devkit's last row is accepted only where the devkit
    stopped at its 3 s horizon and the instance goes on (not checkable from the rows)."""
    xy = helper.get_future_for_agent(v["instance_token"], kf["sample_token"], seconds=3, in_agent_frame=False)
    anns = helper.get_future_for_agent(v["instance_token"], kf["sample_token"], seconds=3, in_agent_frame=False, just_xy=False)
    start = nusc.get("sample_annotation", tok)
    t0 = nusc.get("sample", start["sample_token"])["timestamp"]
    pts = [(t0, np.array(start["translation"][:2]))] + [
        (nusc.get("sample", r["sample_token"])["timestamp"], np.asarray(p)) for r, p in zip(anns, xy)]
    goes_on = bool(anns) and anns[-1]["next"] != ""
    for k, p in enumerate(v["future_global"], start=1):
        tau = t0 + round(k * 0.5e6)
        bracket = next(((a, b) for a, b in zip(pts, pts[1:]) if a[0] <= tau <= b[0]), None)
        if bracket is None:
            if p is not None and not goes_on:
                fail(f"box {tok}: liranet has a future point at +{0.5 * k} s, the devkit's helper has only {len(xy)} rows")
            continue
        (ta, pa), (tb, pb) = bracket
        want = pa + (pb - pa) * (tau - ta) / (tb - ta)
        if p is None:
            if tb - ta <= 1.0e6:
                fail(f"box {tok}: no liranet future at +{0.5 * k} s, the devkit's rows give {want.tolist()}")
            continue
        if not close(p, want, POS_TOL):
            fail(f"box {tok}: future +{0.5 * k} s devkit {want.tolist()} (rows {len(xy)}), liranet {p}")
        checked["future_points"] += 1
    checked["futures"] += 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dataroot", required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--stats", required=True, help="output of liranet dataset stats")
    ap.add_argument("--dump", required=True, help="output of liranet dataset dump")
    a = ap.parse_args()
    stats = json.load(open(a.stats))
    dump = json.load(open(a.dump))
    print(f"nuscenes-devkit {pkg_version('nuscenes-devkit')}")
    nusc = NuScenes(version=a.version, dataroot=a.dataroot, verbose=False)

    # Tables and channels.
    for t in TABLES:
        n = len(getattr(nusc, t))
        if dump["tables"][t] != n:
            fail(f"table {t}: liranet {dump['tables'][t]}, devkit {n}")
    per_channel = {}
    for sd in nusc.sample_data:
        per_channel[sd["channel"]] = per_channel.get(sd["channel"], 0) + 1
    if per_channel != dump["sample_data_per_channel"]:
        fail(f"sample_data per channel: liranet {dump['sample_data_per_channel']}, devkit {per_channel}")
    if per_channel != stats["sample_data"]:
        fail(f"stats sample_data: liranet {stats['sample_data']}, devkit {per_channel}")

    # Files: counts and ego poses.
    radar_sum, lidar_sum = {}, 0
    seen = set()
    for f in dump["files"]:
        sd = nusc.get("sample_data", f["token"])
        seen.add(f["token"])
        path = os.path.join(a.dataroot, sd["filename"])
        if sd["filename"] != f["filename"] or sd["timestamp"] != f["timestamp"] or sd["is_key_frame"] != f["is_key_frame"] or sd["channel"] != f["channel"]:
            fail(f"{f['token']}: record differs: devkit {sd['filename']} {sd['timestamp']} {sd['is_key_frame']}, liranet {f}")
        ep = nusc.get("ego_pose", sd["ego_pose_token"])
        if not close(ep["translation"], f["ego_pose"]["translation"], POS_TOL):
            fail(f"{f['token']}: ego translation devkit {ep['translation']}, liranet {f['ego_pose']['translation']}")
        q, ql = np.array(ep["rotation"]), np.array(f["ego_pose"]["rotation"])
        if not (close(q, ql, Q_TOL) or close(q, -ql, Q_TOL)):
            fail(f"{f['token']}: ego rotation devkit {ep['rotation']}, liranet {f['ego_pose']['rotation']}")
        if sd["sensor_modality"] == "lidar":
            pc = LidarPointCloud.from_file(path)
            n = pc.nbr_points()
            lidar_sum += n
            if n != f["counts"]["points"]:
                fail(f"{sd['filename']}: lidar points devkit {n}, liranet {f['counts']['points']}")
            check_sums(sd["filename"], pc.points.astype(np.float64), [0, 1, 2, 3], f["sums"]["x y z intensity"])
        elif sd["sensor_modality"] == "radar":
            RadarPointCloud.default_filters()
            nd = RadarPointCloud.from_file(path).nbr_points()
            RadarPointCloud.disable_filters()
            pc = RadarPointCloud.from_file(path)
            na = pc.nbr_points()
            RadarPointCloud.default_filters()
            check_sums(sd["filename"], pc.points.astype(np.float64), [0, 1, 2, 5, 6, 7, 8, 9], f["sums"]["x y z rcs vx vy vx_comp vy_comp"])
            s = radar_sum.setdefault(sd["channel"], {"all": 0, "default_filtered": 0})
            s["all"] += na
            s["default_filtered"] += nd
            if (na, nd) != (f["counts"]["all"], f["counts"]["default_filtered"]):
                fail(f"{sd['filename']}: radar points devkit all {na} / default {nd}, liranet {f['counts']}")
        checked["files"] += 1
    missing = [sd["token"] for sd in nusc.sample_data if sd["sensor_modality"] in ("lidar", "radar") and sd["token"] not in seen]
    if missing:
        fail(f"{len(missing)} lidar/radar sample_data not in liranet's stream, e.g. {missing[:3]}")

    # Keyframes: vehicle boxes in the ego frame, futures.
    helper = PredictHelper(nusc)
    n_kf = 0
    for kf in dump["keyframes"]:
        sample = nusc.get("sample", kf["sample_token"])
        lt = sample["data"]["LIDAR_TOP"]
        if lt != kf["lidar_token"] or sample["timestamp"] != kf["timestamp"]:
            fail(f"sample {kf['sample_token']}: LIDAR_TOP {lt} at {sample['timestamp']}, liranet {kf['lidar_token']} at {kf['timestamp']}")
        sd = nusc.get("sample_data", lt)
        cs = nusc.get("calibrated_sensor", sd["calibrated_sensor_token"])
        _, boxes, _ = nusc.get_sample_data(lt)
        dev = {}
        for b in boxes:
            if b.name not in VEHICLES:
                continue
            b.rotate(Quaternion(cs["rotation"]))
            b.translate(np.array(cs["translation"]))
            dev[b.token] = b
        mine = {v["annotation_token"]: v for v in kf["vehicles"]}
        if set(dev) != set(mine):
            fail(f"sample {kf['sample_token']}: vehicle boxes differ: devkit-only {sorted(set(dev) - set(mine))[:3]}, liranet-only {sorted(set(mine) - set(dev))[:3]}")
        for tok in set(dev) & set(mine):
            b, v = dev[tok], mine[tok]
            if not close(b.center, v["centre_ego"], POS_TOL):
                fail(f"box {tok}: centre devkit {b.center.tolist()}, liranet {v['centre_ego']}")
            if not close(b.wlh, v["size_wlh"], POS_TOL):
                fail(f"box {tok}: wlh devkit {b.wlh.tolist()}, liranet {v['size_wlh']}")
            if abs(wrap(b.orientation.yaw_pitch_roll[0] - v["yaw_ego"])) > ANG_TOL:
                fail(f"box {tok}: yaw devkit {b.orientation.yaw_pitch_roll[0]}, liranet {v['yaw_ego']}")
            checked["boxes"] += 1
            check_future(nusc, helper, tok, v, kf)
        n_kf += 1
    if n_kf != len(nusc.sample):
        fail(f"keyframes: liranet {n_kf}, devkit samples {len(nusc.sample)}")

    # Stats.
    vehicle_anns = sum(1 for r in nusc.sample_annotation if r["category_name"] in VEHICLES)
    prefix_anns = sum(1 for r in nusc.sample_annotation if r["category_name"].startswith("vehicle."))
    want = {"scenes": len(nusc.scene), "samples": len(nusc.sample), "annotations": len(nusc.sample_annotation),
            "vehicle_annotations": vehicle_anns, "lidar_points": lidar_sum}
    for k, v in want.items():
        if stats[k] != v:
            fail(f"stats {k}: liranet {stats[k]}, devkit {v}")
    if stats["radar_points"] != radar_sum:
        fail(f"stats radar_points: liranet {stats['radar_points']}, devkit {radar_sum}")

    # Map expansions: the devkit's NuScenesMap loads each file (every layer it expects present) and
    # discretises every lane as liranet does. Its location list is fixed to the four real maps,
    # so the exported locations are added to it for the check.
    from nuscenes.map_expansion import map_api
    for loc, exp in dump.get("map_expansion", {}).items():
        if loc not in map_api.locations:
            map_api.locations.append(loc)
        nmap = map_api.NuScenesMap(dataroot=a.dataroot, map_name=loc)
        dev = nmap.discretize_lanes(list(exp["lanes"].keys()), exp["resolution_m"])
        for tok, poses in exp["lanes"].items():
            if len(dev[tok]) != len(poses):
                fail(f"map {loc} lane {tok}: devkit {len(dev[tok])} poses, liranet {len(poses)}")
                continue
            for p, q in zip(dev[tok], poses):
                if not close(p[:2], q[:2], 1e-9) or abs(wrap(p[2] - q[2])) > 1e-9:
                    fail(f"map {loc} lane {tok}: devkit pose {p}, liranet {q}")
                    break
            checked["lane_poses"] = checked.get("lane_poses", 0) + len(poses)
        if len(nmap.lane) + len(nmap.lane_connector) != len(exp["lanes"]):
            fail(f"map {loc}: devkit {len(nmap.lane)} lanes + {len(nmap.lane_connector)} connectors, liranet {len(exp['lanes'])}")
    print(f"map expansions: {len(dump.get('map_expansion', {}))}, lane poses compared: {checked.get('lane_poses', 0)}")

    print(f"devkit: {len(nusc.scene)} scenes, {len(nusc.sample)} samples, {len(nusc.sample_data)} sample_data, "
          f"{vehicle_anns} vehicle annotations ({prefix_anns} with the 'vehicle.' prefix), {lidar_sum} lidar points, "
          f"radar {radar_sum}")
    print(f"compared {checked['files']} files ({checked['sums']} with their values), {checked['boxes']} vehicle boxes, {checked['futures']} futures "
          f"({checked['future_points']} points)")
    if errors:
        print(f"{len(errors)} MISMATCHES", file=sys.stderr)
        for e in errors[:30]:
            print("  " + e, file=sys.stderr)
        sys.exit(1)
    print("liranet agrees with the nuscenes-devkit")


if __name__ == "__main__":
    main()
