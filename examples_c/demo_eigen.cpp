// liranet C++17 demo with Eigen: poses as Eigen::Isometry3d go straight into the C ABI
// (Isometry3d::matrix().data() is the column-major double[16] liranet expects), and lidar
// points as a PCL-style 32-byte PointXYZI struct are pushed as they are, through the byte stride.
#include <liranet.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// The memory layout of pcl::PointXYZI: x, y, z, padding, intensity, padding (32 bytes).
struct alignas(16) PointXYZI {
  float x, y, z, pad0;
  float intensity;
  float pad1[3];
};
static_assert(sizeof(PointXYZI) == 32, "PCL layout");

void check(liranet_status s, const char* what) {
  if (s != LIRANET_STATUS_OK) {
    throw std::runtime_error(std::string(what) + ": " + liranet_status_str(s) + ": " + liranet_last_error());
  }
}

// RAII owners for the C handles.
struct ContextDeleter {
  void operator()(liranet_context* c) const { liranet_context_destroy(c); }
};
struct InputsDeleter {
  void operator()(liranet_inputs* i) const { liranet_inputs_destroy(i); }
};
using Context = std::unique_ptr<liranet_context, ContextDeleter>;
using Inputs = std::unique_ptr<liranet_inputs, InputsDeleter>;

Eigen::Isometry3d ego_at(double t) {
  // 8 m/s forward, yawing at 0.2 rad/s.
  const double v = 8.0, w = 0.2, r = v / w, yaw = w * t;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(r * std::sin(yaw), r * (1.0 - std::cos(yaw)), 0.0));
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

}  // namespace

int main() {
  try {
    liranet_context* raw = nullptr;
    check(liranet_context_create(R"({"preset":"compact"})", nullptr, &raw), "liranet_context_create");
    Context ctx(raw);

    Eigen::Isometry3d lidar_mount = Eigen::Isometry3d::Identity();
    lidar_mount.translate(Eigen::Vector3d(1.0, 0.0, 1.8));
    Eigen::Isometry3d radar_mount = Eigen::Isometry3d::Identity();
    radar_mount.translate(Eigen::Vector3d(3.6, 0.0, 0.5));

    // A parked car 20 m ahead of the start, in the world frame.
    const Eigen::Vector3d car(20.0, 2.0, 0.8);
    std::vector<PointXYZI> cloud;
    for (int step = 0; step <= 200; ++step) {  // 2 s at 100 Hz poses
      const int64_t t = step * 10000;
      const Eigen::Isometry3d T = ego_at(t * 1e-6);
      check(liranet_push_pose(ctx.get(), t, T.matrix().data()), "liranet_push_pose");
      if (step % 5 == 0) {  // 20 Hz lidar
        cloud.clear();
        const Eigen::Isometry3d world_to_sensor = (T * lidar_mount).inverse();
        for (int i = 0; i < 500; ++i) {
          const Eigen::Vector3d pw = car + Eigen::Vector3d((i % 25) * 0.18 - 2.2, (i / 25) * 0.09 - 0.9, 0.0);
          const Eigen::Vector3d ps = world_to_sensor * pw;
          cloud.push_back(PointXYZI{float(ps.x()), float(ps.y()), float(ps.z()), 0.f, 0.7f, {0.f, 0.f, 0.f}});
        }
        liranet_lidar_sweep sweep{};
        sweep.timestamp_us = t;
        Eigen::Map<Eigen::Matrix4d>(sweep.extrinsic) = lidar_mount.matrix();
        sweep.points = cloud.data();
        sweep.num_points = cloud.size();
        sweep.layout = liranet_lidar_layout_pcl_xyzi();
        check(liranet_push_lidar(ctx.get(), &sweep), "liranet_push_lidar");
      }
      if (step % 8 == 3) {  // ~13 Hz radar: one detection on the parked car
        const Eigen::Isometry3d world_to_sensor = (T * radar_mount).inverse();
        const Eigen::Vector3d ps = world_to_sensor * car;
        // The raw radial velocity of a static target is minus the sensor velocity along the ray.
        const Eigen::Vector3d u_world = (T * radar_mount).linear() * ps.normalized();
        const double yaw = 0.2 * t * 1e-6;
        const Eigen::Vector3d v_ego(8.0 * std::cos(yaw), 8.0 * std::sin(yaw), 0.0);
        const Eigen::Vector3d lever = T.linear() * radar_mount.translation();
        const Eigen::Vector3d v_sensor = v_ego + Eigen::Vector3d(0, 0, 0.2).cross(lever);
        const float det[5] = {float(ps.x()), float(ps.y()), float(ps.z()), 12.f, float(-v_sensor.dot(u_world))};
        liranet_radar_frame frame{};
        frame.timestamp_us = t;
        frame.sensor_id = 0;
        Eigen::Map<Eigen::Matrix4d>(frame.extrinsic) = radar_mount.matrix();
        frame.points = det;
        frame.num_points = 1;
        frame.layout = liranet_radar_layout_packed();
        check(liranet_push_radar(ctx.get(), &frame), "liranet_push_radar");
      }
    }

    liranet_inputs* in_raw = nullptr;
    check(liranet_compute_inputs(ctx.get(), 2000000, &in_raw), "liranet_compute_inputs");
    Inputs in(in_raw);
    liranet_inputs_info info{};
    check(liranet_inputs_get_info(in.get(), &info), "liranet_inputs_get_info");
    std::printf("lidar sweeps %u/%u, points in grid (slot 0) %llu, radar detections in 0.5 s: ", info.lidar_sweeps_present,
                info.lidar_sweeps, static_cast<unsigned long long>(info.lidar_points_in_grid[0]));
    unsigned long long total = 0;
    for (uint32_t m = 0; m < info.radar_sweeps; ++m) total += info.radar_points_per_sweep[m];
    std::printf("%llu\n", total);

    // Where does the parked car appear in the reference frame? Compare with Eigen's answer.
    const Eigen::Vector3d expect = ego_at(2.0).inverse() * car;
    liranet_tensor pts{};
    check(liranet_inputs_get_tensor(in.get(), LIRANET_TENSOR_RADAR_POINTS, &pts), "liranet_inputs_get_tensor");
    const float* p = static_cast<const float*>(pts.data);
    double worst_v = 0.0, worst_pos = 0.0;
    for (uint64_t i = 0; i < pts.shape[0]; ++i) {
      worst_pos = std::max(worst_pos, std::hypot(p[5 * i] - expect.x(), p[5 * i + 1] - expect.y()));
      worst_v = std::max(worst_v, double(std::hypot(p[5 * i + 3], p[5 * i + 4])));
    }
    std::printf("parked car expected at (%.2f, %.2f) in the reference frame; radar points within %.3f m of it, "
                "compensated speed at most %.3f m/s\n",
                expect.x(), expect.y(), worst_pos, worst_v);
    if (worst_pos > 0.05 || worst_v > 0.1) {
      std::fprintf(stderr, "motion compensation disagrees with Eigen\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
